#pragma once
// One agent's self-controller, eq. 18: u_i = ug_i + (ucr_i + uct_i) + uo_i.
// It sees only what its own sensing ring S_i reports (eq. 4-6): nothing global, nothing about other agents' goals.

#include "swirl/fields.hpp"
#include "swirl/shape.hpp"

#include <algorithm>
#include <limits>
#include <vector>

namespace swirl {

inline constexpr double kUnlimited = std::numeric_limits<double>::infinity();

/// How a body moves under its command (docs/design.md, "Robots").
enum class DynamicsKind {
  SingleIntegrator,  ///< x' = u: the command is the velocity (the paper's eq. 7)
  Unicycle,          ///< a pose (x, y, theta); the command is (v, omega): speed along the heading, turn rate
  DoubleIntegrator,  ///< x'' = a: the velocity is state, the command is the acceleration
};

/// The motion model of one agent and its limits (SI units, radians).
struct DynamicsParams {
  DynamicsKind kind = DynamicsKind::SingleIntegrator;
  double max_acceleration = kUnlimited;          ///< |dv/dt| (unicycle) or |a| (double integrator) [m/s^2]
  double max_turn_rate = kUnlimited;             ///< |omega|, unicycle [rad/s]
  double max_angular_acceleration = kUnlimited;  ///< |d omega/dt|, unicycle [rad/s^2]
  bool reverse = false;                          ///< unicycle: v < 0 allowed
  double heading = 0.0;                          ///< unicycle: theta at the start, from +x toward +y [rad]
};

/// Everything that defines one agent. Lengths in metres, speeds in metres per second.
struct AgentParams {
  int id = 0;
  double radius = 1.0;          ///< rho_i, eq. 1
  double sensing_range = 1.5;   ///< width of the ring S_i beyond the body: rho'_i = radius + sensing_range (eq. 2)
  double target_radius = 2.5;   ///< radius of the target zone T_i around the goal (eq. 3), >= rho'_i
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();     ///< C_i; for a constant PRF, the finish plane through C_i normal to the flow
  WeightParams weight;
  CrfParams crf;
  PurposeParams purpose;
  GuardParams guard;
  bool cooperative = true;      ///< false: the CRF is ignored (Case 4's malfunctioning D2)
  bool circulation = true;      ///< false: uct = 0 (Case 6 without circulation)
  double max_speed = kUnlimited;  ///< |u| limit, applied last, after the sum of eq. 18 [m/s]
  /// true: u is filtered so that no Euler step of dt can make an overlap (safety.hpp, docs/design.md);
  /// false: the paper's own behaviour, with only the contact projection of the barrier weight.
  bool safety = true;
  DynamicsParams dynamics;      ///< the default: a single integrator, as in the paper
  /// The body's shape (2-D); the default is the paper's disc. For any other shape, `radius` is its bounding radius.
  ShapeParams shape;
};

/// The direction of agent `p`'s shape [rad]: its fixed heading, or, for a unicycle whose pose faces `theta`, that
/// turned by the shape's heading.
inline double shapeHeading(const AgentParams& p, double theta) {
  return p.dynamics.kind == DynamicsKind::Unicycle ? theta + p.shape.heading : p.shape.heading;
}

/// True for a capsule or box on a unicycle: its outline turns with its pose.
inline bool turnsWithPose(const AgentParams& p) {
  return p.dynamics.kind == DynamicsKind::Unicycle && p.shape.kind != ShapeKind::Disc;
}

/// The outline of agent `p`'s body centred at `x`, a unicycle facing `theta` (its start's heading by default) (2-D).
inline Outline outlineAt(const AgentParams& p, const Vec3& x, double theta) {
  return outlineOf(p.shape, p.radius, x, shapeHeading(p, theta));
}
inline Outline outlineAt(const AgentParams& p, const Vec3& x) { return outlineAt(p, x, p.dynamics.heading); }

/// Zero for a point goal; for a constant PRF, the unit flow direction: its goal is the finish plane through C
/// normal to it.
inline Vec3 finishDirection(const AgentParams& p) {
  return p.purpose.kind == PurposeKind::Constant ? Vec3(p.purpose.velocity.normalized()) : Vec3(Vec3::Zero());
}

/// How far `x` is from a goal [m]: from the finish plane through `goal` normal to `flow` (0 past it), or, for a
/// zero `flow`, from the point `goal`.
inline double goalDistance(const Vec3& goal, const Vec3& flow, const Vec3& x) {
  if (flow != Vec3::Zero()) return std::max(0.0, (goal - x).dot(flow));
  return (goal - x).norm();
}

/// True for an agent that maps what its ring sees (harmonic PRF, unknown map): it needs boundary samples.
inline bool mapsWhatItSenses(const AgentParams& p) {
  return p.purpose.kind == PurposeKind::Harmonic && !p.purpose.known_map;
}

/// A neighbour seen in the ring (eq. 6): where it is relative to me and how big it is.
struct NeighbourObservation {
  Vec3 offset;    ///< x_j - x_i, world frame [m]
  double radius;  ///< rho_j [m]
  /// The circulation sense toward it: +1, the common sense of eq. 16; -1 for a body that this agent has seen hold
  /// still and passes on the other side (the agent's own memory, stillness.hpp; the world never sets it).
  int sense = 1;
  /// True for a body this agent has seen hold still (stillness.hpp). With the safety filter on, such a body is
  /// passed by circulation alone: the filter, not the radial push, keeps the gap, so ug can carry the agent to the
  /// body's surface, where the circulation is strongest, and around it. The circulation is weighted by how hard ug
  /// still pulls (|ug| over its cap), so it fades as the agent reaches a goal that lies beside the body.
  bool still = false;
  /// How far the neighbour would still travel if it braked now, as hard as it can, its turn included [m]: 0 for a
  /// single integrator or a body at rest (dynamics.hpp). An agent keeps its own stopping path clear of it.
  double stopping_distance = 0.0;
  /// Where the true outlines meet, for a pair where either body is not a disc: its OutlineContact in
  /// Sensing::contacts. -1 for two discs, whose gap and normal follow from offset and radius.
  int contact = -1;
};

/// Where an agent and a neighbour meet when either body is not a disc (shape.hpp): the true outlines' nearest points.
struct OutlineContact {
  double gap = 0.0;             ///< between the outlines [m], negative in overlap
  Vec3 normal = Vec3::UnitX();  ///< unit, from this agent's nearest point toward the neighbour's
  /// The neighbour's nearest point p_j - x_i [m]; this agent's is nearest - gap normal. (With the outlines'
  /// cores overlapping, which the safety filter never lets happen, it is the midpoint of the two cores' centres.)
  Vec3 nearest = Vec3::Zero();
  double contact_radius = 0.0;  ///< the neighbour's contactRadius() [m]
};

/// An obstacle boundary point seen in the ring (S_i intersect Gamma, eq. 4).
struct BoundaryObservation {
  Vec3 offset;  ///< p - x_i, p the nearest boundary point of one obstacle, world frame [m]
  Vec3 normal;  ///< unit normal at p out of the obstacle [-]
  /// True for an agent that is not a disc: `gap` is then its outline's gap to the obstacle [m] (negative in
  /// penetration) and p the obstacle's point nearest to the outline. For a disc the gap is -offset . normal - rho_i.
  bool shaped = false;
  double gap = 0.0;
};

/// Agent `p`'s gap to the obstacle boundary it observes in `b` [m], negative in penetration.
inline double boundaryGap(const AgentParams& p, const BoundaryObservation& b) {
  return b.shaped ? b.gap : -b.offset.dot(b.normal) - p.radius;
}

/// What the world tells agent i at one step: its own ring, nothing else.
struct Sensing {
  std::vector<NeighbourObservation> neighbours;
  std::vector<BoundaryObservation> boundary;
  /// Samples of the obstacle boundary inside the ring (S_i intersect Gamma, eq. 4) as offsets p - x_i [m], for
  /// agents that map what they see (the harmonic PRF). Empty for the others.
  std::vector<Vec3> surface;
  /// The nearest points of each pair where either body is not a disc (NeighbourObservation::contact); else empty.
  std::vector<OutlineContact> contacts;
};

/// The control and the terms it is made of, for recording. With the safety filter on, u = ug + ucr + uct + uo + us
/// exactly; without it, `u` is after the speed limit and the terms are before.
struct Command {
  Vec3 u = Vec3::Zero();
  Vec3 ug = Vec3::Zero();   ///< PRF, eq. 11
  Vec3 ucr = Vec3::Zero();  ///< radial CRF, eq. 15
  Vec3 uct = Vec3::Zero();  ///< tangential CRF, eq. 16
  Vec3 uo = Vec3::Zero();   ///< obstacle guard, eq. 28
  Vec3 us = Vec3::Zero();   ///< what the safety filter removed (the speed caps included); zero with safety off
  /// The command the body's motion model takes (dynamics.hpp): the velocity u itself for a single integrator, the
  /// acceleration [m/s^2] for a double integrator, (v [m/s], omega [rad/s], 0) for a unicycle.
  Vec3 actuation = Vec3::Zero();
  int replans = 0;          ///< how often the agent's purpose field has been solved so far (EHPC, Q_i = 1)
};

/// A purpose field computed elsewhere (the harmonic field of eq. 13, planner.hpp). It replaces ug when given.
class PurposeField {
 public:
  virtual ~PurposeField() = default;
  /// ug at position x [m/s].
  virtual Vec3 velocity(const Vec3& x) const = 0;
};

/// ug at `x`: from `purpose_override` when not null, else from `params.purpose`.
Vec3 purposeVelocity(const AgentParams& params, const Vec3& x, const PurposeField* purpose_override);

/// u_i of eq. 18 for agent `params` at position `x`, from its own sensing.
/// `purpose_override`, when not null, supplies ug in place of `params.purpose`. `purpose_weight` scales ug: -1 while
/// the agent gives way (yielding.hpp).
/// `dt` is the step the command will be applied for [s]: the safety filter keeps every Euler step of dt free of
/// overlap. dt = 0 is continuous time: then only a body in contact bounds u.
Command computeCommand(const AgentParams& params, const Vec3& x, const Sensing& sensing,
                       const PurposeField* purpose_override = nullptr, double dt = 0.0, double purpose_weight = 1.0);

/// The safety filter alone (docs/design.md): the velocity nearest to `nominal` with |u| <= max_speed and, when
/// dt > 0, |u| <= (sensing_range - margin) / (2 dt), that closes at most half the gap to each sensed neighbour and
/// the whole gap to each sensed obstacle in one step of dt.
Vec3 safeVelocity(const AgentParams& params, const Vec3& nominal, const Sensing& sensing, double dt);

}  // namespace swirl
