#pragma once
// What one agent keeps from its own successive samples, and the command it makes from each. The agent process and
// the in-process simulator both call these, so that lockstep reproduces the simulator to the last bit.

#include "swirl/controller.hpp"
#include "swirl/dynamics.hpp"
#include "swirl/stillness.hpp"
#include "swirl/yielding.hpp"

namespace swirl {

struct AgentMemory {
  /// For agent `params` in a run whose deadlock window is `deadlock_window` [s].
  AgentMemory(const AgentParams& params, double deadlock_window)
      : stillness(contactRadius(params.shape, params.radius)), yielding(params, deadlock_window) {}
  StillnessMemory stillness;  ///< which neighbours hold still, and on which side to pass each
  Yielding yielding;          ///< when it gives way

  /// True when, while its neighbours stay put, nothing this memory says will change: every neighbour is seen
  /// still, and the agent will not give way.
  bool settled() const { return stillness.allStill() && !yielding.mayGiveWay(); }
};

/// u_i of eq. 18 for one sample at `time` [s] from position `x`: the memory takes the sample in (marking the still
/// neighbours in `sensing`), computeCommand runs with its give-way weight, and the memory notes what the safety
/// filter did. Then the body's model tracks u from `motion`, its own state (Command::actuation, dynamics.hpp).
/// `purpose` and `dt` as in computeCommand.
Command commandFromSample(const AgentParams& params, const Vec3& x, const MotionState& motion, double time,
                          Sensing& sensing, const PurposeField* purpose, double dt, AgentMemory& memory);

/// The command at an intermediate state (RK4's stages), from what the memory holds, without taking anything in.
Command commandFromMemory(const AgentParams& params, const Vec3& x, Sensing& sensing, const PurposeField* purpose,
                          double dt, const AgentMemory& memory);

}  // namespace swirl
