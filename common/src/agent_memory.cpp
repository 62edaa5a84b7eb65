#include "swirl/agent_memory.hpp"

namespace swirl {

Command commandFromSample(const AgentParams& params, const Vec3& x, const MotionState& motion, double time,
                          Sensing& sensing, const PurposeField* purpose, double dt, AgentMemory& memory) {
  const Vec3 ug = purposeVelocity(params, x, purpose);
  memory.stillness.observe(x, time, ug, params.crf.axis, sensing);
  const double purpose_weight = memory.yielding.observe(x, time, ug, sensing);
  Command command = computeCommand(params, x, sensing, purpose, dt, purpose_weight);
  memory.yielding.noteCommand(command);
  command.actuation = actuate(params, motion, command.u, sensing, dt);
  return command;
}

Command commandFromMemory(const AgentParams& params, const Vec3& x, Sensing& sensing, const PurposeField* purpose,
                          double dt, const AgentMemory& memory) {
  memory.stillness.mark(x, sensing);
  Command command = computeCommand(params, x, sensing, purpose, dt, memory.yielding.weight());
  command.actuation = command.u;  // RK4's stages: single integrators only
  return command;
}

}  // namespace swirl
