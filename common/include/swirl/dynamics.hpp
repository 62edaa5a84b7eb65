#pragma once
// Robots: the unicycle and the double integrator beside the paper's single integrator (x' = u, eq. 7). The field
// u_i of eq. 18 is the desired velocity; a tracking law turns it into the model's command, and a braking form of
// the safety filter keeps every body able to stop within its share of each gap it senses (docs/design.md,
// "Robots"). Units: metres, seconds, radians. Frame: world; headings from +x toward +y.

#include "swirl/controller.hpp"

#include <string>

namespace swirl {

/// The scenario's name of a model: single_integrator, unicycle or double_integrator.
const char* modelName(DynamicsKind kind);

/// The model of that name, if it is one: true, and `kind` set.
bool modelNamed(const std::string& name, DynamicsKind& kind);

/// The state a motion model carries beyond the position.
struct MotionState {
  Vec3 velocity = Vec3::Zero();  ///< world frame [m/s]: the double integrator's state; v along theta for a unicycle
  double speed = 0.0;            ///< unicycle: v, signed (< 0 in reverse) [m/s]
  double heading = 0.0;          ///< unicycle: theta [rad], in [-pi, pi]
  double turn_rate = 0.0;        ///< unicycle: omega [rad/s]
};

/// The state at the start: at rest, facing dynamics.heading.
MotionState initialMotion(const AgentParams& params);

/// True for a model whose velocity cannot change at once (unicycle, double integrator).
inline bool hasInertia(const AgentParams& params) { return params.dynamics.kind != DynamicsKind::SingleIntegrator; }

/// How far the body still travels if it brakes from now on as hard as its limits allow, one held command per step
/// of dt [m]; for a capsule or box unicycle, with the most its turn while braking moves its outline. 0 for a single
/// integrator, which stops at once.
double stoppingDistance(const AgentParams& params, const MotionState& state, double dt);

/// The model's command for one step of dt (Command::actuation): it tracks `desired` (the velocity of eq. 18) within
/// the limits and, with safety on, keeps the body able to stop within its share of every gap in `sensing`. A single
/// integrator's command is `desired` itself.
Vec3 actuate(const AgentParams& params, const MotionState& state, const Vec3& desired, const Sensing& sensing,
             double dt);

/// The command that brakes as hard as the limits allow over a step of dt: the world's command for a robot that did
/// not answer in time (a single integrator stops: zero). Its path stays within the body's present stopping path.
Vec3 brakingCommand(const AgentParams& params, const MotionState& state, double dt);

/// Empty when `command` is one that actuate() could give a body of `params` in `state` over a step of dt: within
/// its speed, turn-rate and acceleration limits, forward only without `reverse`. Else what it breaks, with the
/// values. A single integrator's command is not checked here.
std::string actuationFault(const AgentParams& params, const MotionState& state, const Vec3& command, double dt);

/// Advances `position` and `state` by one step of dt under `command` (actuate()'s), held over the step and
/// integrated exactly. Returns the displacement [m].
Vec3 advance(const AgentParams& params, const Vec3& command, double dt, Vec3& position, MotionState& state);

}  // namespace swirl
