#include "swirl/agent_memory.hpp"

namespace swirl {

Command commandFromSample(const AgentParams& params, const Vec3& x, const MotionState& motion, double time,
                          Sensing& sensing, const PurposeField* purpose, double dt, AgentMemory& memory) {
  const Vec3 ug = purposeVelocity(params, x, purpose);
  memory.stillness.observe(x, time, ug, params.crf.axis, sensing);
  const double purpose_weight = memory.yielding.observe(x, time, ug, sensing);
  Command command = computeCommand(params, x, sensing, purpose, dt, purpose_weight);
  command.actuation = actuate(params, motion, command.u, sensing, dt);
  const bool turning_shape = turnsWithPose(params);
  if (params.dynamics.kind != DynamicsKind::DoubleIntegrator && !turning_shape) {
    memory.yielding.noteCommand(command, command.u.norm());
    return command;
  }
  // A double integrator's braking form may hold it where u would not: at rest against a body, the only steps it
  // could still stop from lead away along the normal (docs/design.md, "Robots"). A capsule or box unicycle may be
  // held from turning too: its body moves as fast as its centre plus its core's reach times its turn rate. (A disc
  // unicycle can always turn in place, and turning is no wedge.)
  MotionState after = motion;
  Vec3 at = Vec3::Zero();
  double moved_speed = (advance(params, command.actuation, dt, at, after) / dt).norm();
  if (turning_shape) moved_speed += coreReach(params.shape) * std::abs(command.actuation.y());
  memory.yielding.noteCommand(command, moved_speed);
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
