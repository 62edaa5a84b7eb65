#include "swirl/dynamics.hpp"

#include "swirl/safety.hpp"

#include "show_number.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace swirl {

namespace {

constexpr double kPi = 3.14159265358979323846;

double wrapAngle(double a) { return std::remainder(a, 2.0 * kPi); }

/// `value` brought `by` (>= 0) closer to 0, and no further: one step of braking.
double towardZero(double value, double by) { return std::copysign(std::max(0.0, std::abs(value) - by), value); }

/// The path still covered by commands held dt each that fall by `decrement` [m/s] a step from `speed`, the first
/// of them one decrement below it: dt * sum over m >= 1 of (speed - m decrement)+ [m].
double pathWhileSlowing(double speed, double decrement, double dt) {
  if (!(decrement < kUnlimited) || speed <= 0.0) return 0.0;
  const double n = std::floor(speed / decrement);
  return dt * (n * speed - decrement * n * (n + 1.0) / 2.0);
}

/// The stopping distance from `speed` (stoppingDistance()): a unicycle's speed falls by max_acceleration dt a step;
/// a double integrator braking straight covers in each step the mean of its two end speeds times dt.
double stopFrom(const AgentParams& p, double speed, double dt) {
  if (!hasInertia(p)) return 0.0;
  const double slowing = pathWhileSlowing(speed, p.dynamics.max_acceleration * dt, dt);
  return p.dynamics.kind == DynamicsKind::DoubleIntegrator ? 0.5 * speed * dt + slowing : slowing;
}

/// How far a turning capsule or box unicycle's outline may still move through its turn while it brakes from
/// `turn_rate` [rad/s] [m]: its core's reach times the angle it still turns (docs/design.md, "Shapes that turn");
/// 0 for a disc, and 0 for a turn rate that one step's braking ends.
double sweepWhileSlowing(const AgentParams& p, double turn_rate, double dt) {
  if (!turnsWithPose(p)) return 0.0;
  const double reach = coreReach(p.shape);
  return reach * pathWhileSlowing(std::abs(turn_rate), p.dynamics.max_angular_acceleration * dt, dt);
}

/// Where a body may go in one step of dt and still stop within its share of each gap it senses (docs/design.md,
/// "Robots"), for a step d [m] along a path of length l (|d| for a straight step, the arc for a unicycle) followed
/// by a stopping path of length r [m] (for a turning capsule or box, the turn while braking included): l + r <=
/// cap (half the ring's width) and, for each bound b, normal . d + r <= b (the end, and its stopping path) and
/// (normal . d + l) / 2 <= b (every point of the path on the way). Toward a neighbour the bound is half of what the
/// two stopping paths leave of the gap, plus its own stopping path; toward an obstacle, the whole gap. allow()
/// checks these; allowTurning() the unicycle's form of them ("Shapes that turn").
struct TravelLimits {
  struct Bound {
    Vec3 normal;
    double bound;  ///< [m]
  };
  double cap = kUnlimited;
  std::vector<Bound> bounds;

  bool allow(const Vec3& step, double path, double stop) const {
    if (path + stop > cap) return false;
    for (const Bound& b : bounds) {
      const double along = b.normal.dot(step);
      if (along + stop > b.bound || along + path > 2.0 * b.bound) return false;
    }
    return true;
  }

  /// allow() for a body that also turns by `angle` [rad] about its centre over the step, its centre on an arc of
  /// that angle: along each normal, the most its core gains by the turn on the way (way) and at the end (end) join
  /// the centre's; reach |angle| joins the path in the cap. On the way the centre stays within the arc's sagitta
  /// of its chord, which bounds it more tightly than (normal . d + l) / 2 where the step leads off the normal.
  template <typename Gain>
  bool allowTurning(const Vec3& step, double path, double stop, double angle, double reach, const Gain& gain) const {
    if (path + reach * std::abs(angle) + stop > cap) return false;
    const double turn = std::abs(angle);
    const double sagitta = turn > kPi ? path : path * (turn < 1e-4 ? turn / 8.0 : (1.0 - std::cos(0.5 * turn)) / turn);
    for (const Bound& b : bounds) {
      const double along = b.normal.dot(step);
      const auto [way, end] = gain(b.normal);  // a ReachGain
      const double on_the_way = std::min(0.5 * (along + path), std::max(0.0, along) + sagitta);
      // Below 0 by rounding only (at least the stopping path under the invariant): taken as 0, so a step that
      // loses nothing along the normal stays allowed; a pair's shares then exceed its gap by that rounding at most.
      const double bound = std::max(0.0, b.bound);
      if (along + end + stop > bound || on_the_way + way > bound) return false;
    }
    return true;
  }
};

/// How much a turn adds to a body's reach along a normal [m]: the most on the way, and at the end.
struct ReachGain {
  double way = 0.0;
  double end = 0.0;
};

/// The core of an outline centred at the origin (world axes, 2-D), for how far it reaches along a normal as it
/// turns.
struct TurningCore {
  const Outline& core;

  /// The most the core's reach along `normal` grows while it turns by an angle between 0 and `angle` [rad] (whose
  /// cosine and sine are `c` and `s`), and at `angle`: each core point rho gives normal . R(a) rho = A cos a +
  /// B sin a, whose largest value on the interval is its peak hypot(A, B) where the interval holds the peak's
  /// angle, else at an end.
  ReachGain gain(const Vec3& normal, double angle, double c, double s) const {
    const double lo = std::min(0.0, angle), hi = std::max(0.0, angle), mid = 0.5 * (lo + hi);
    double base = -kUnlimited, way = -kUnlimited, end = -kUnlimited;
    for (int k = 0; k < core.count; ++k) {
      const Vec3& r = core.core[k];
      const double a = normal.x() * r.x() + normal.y() * r.y(), b = normal.y() * r.x() - normal.x() * r.y();
      const double at_end = a * c + b * s;
      const bool peak_inside = std::abs(std::remainder(std::atan2(b, a) - mid, 2.0 * kPi)) <= 0.5 * (hi - lo);
      base = std::max(base, a);
      end = std::max(end, at_end);
      way = std::max({way, a, at_end, peak_inside ? std::hypot(a, b) : -kUnlimited});
    }
    return {way - base, end - base};
  }
};

/// The limits for agent `p` whose stopping path is `own_stop` now [m]; none with safety off. Kept for its
/// storage.
const TravelLimits& travelLimits(const AgentParams& p, double own_stop, const Sensing& sensing) {
  thread_local TravelLimits limits;
  limits.bounds.clear();
  limits.cap = p.safety ? 0.5 * std::max(0.0, p.sensing_range - kSafetyMargin) : kUnlimited;
  if (!p.safety) return limits;
  if (p.cooperative)  // a non-cooperative agent gives way to nobody, as a non-cooperative single integrator
    for (const NeighbourObservation& n : sensing.neighbours) {
      if (n.contact >= 0) {  // the outlines' gap along their nearest-point normal (shape.hpp)
        const OutlineContact& c = sensing.contacts[n.contact];
        limits.bounds.push_back({c.normal, 0.5 * (c.gap - kSafetyMargin + own_stop - n.stopping_distance)});
        continue;
      }
      const double distance = n.offset.norm();
      const double gap = distance - p.radius - n.radius;
      const Vec3 towards = distance > 0.0 ? Vec3(n.offset / distance) : Vec3(Vec3::UnitX());
      limits.bounds.push_back({towards, 0.5 * (gap - kSafetyMargin + own_stop - n.stopping_distance)});
    }
  for (const BoundaryObservation& b : sensing.boundary)
    limits.bounds.push_back({-b.normal, boundaryGap(p, b) - kSafetyMargin});
  return limits;
}

/// A t in [0, 1] with feasible(t), given feasible(0), by bisection, which keeps a feasible end: the largest one
/// where the feasible t form an interval (convex bounds), else one that is feasible.
template <typename Feasible>
double largestFeasible(const Feasible& feasible) {
  if (feasible(1.0)) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid) ? lo : hi) = mid;
  }
  return lo;
}

Vec3 actuateUnicycle(const AgentParams& p, const MotionState& s, const Vec3& desired, const Sensing& sensing,
                     double dt) {
  const DynamicsParams& d = p.dynamics;
  // Tracking (docs/design.md): v = |u| cos(e), omega turns the heading error e away as fast as the turn rate and
  // the angular braking allow.
  const double desired_speed = std::hypot(desired.x(), desired.y());
  double error = desired_speed > 0.0 ? wrapAngle(std::atan2(desired.y(), desired.x()) - s.heading) : 0.0;
  // With reverse, the back faces u where u lies behind. Where u lies within 0.25 rad of its side, the body keeps
  // the face it has (backing or driving; at rest, the one it turns toward), so that the face does not flip to and
  // fro there. Without reverse, u behind turns it in place.
  const double along = std::cos(error);
  const bool by_side = std::abs(along) < std::sin(0.25);
  bool back = along < 0.0;
  if (by_side && s.speed != 0.0) back = s.speed < 0.0;
  if (by_side && s.speed == 0.0 && s.turn_rate != 0.0) back = (s.turn_rate > 0.0) != (error > 0.0);
  back = back && d.reverse;
  double v = desired_speed * along;
  if (back) {
    error = wrapAngle(error + kPi);
    v = std::min(v, 0.0);
  } else {
    v = std::max(v, 0.0);
  }
  const double dw = d.max_angular_acceleration * dt;
  const auto tracked_turn = [&](double to_turn) {
    double turn = std::min(d.max_turn_rate, std::abs(to_turn) / dt);
    if (d.max_angular_acceleration < kUnlimited)
      turn = std::min(turn, std::sqrt(2.0 * d.max_angular_acceleration * std::abs(to_turn)));
    double w = std::copysign(turn, to_turn);
    if (dw < kUnlimited) w = std::clamp(w, s.turn_rate - dw, s.turn_rate + dw);
    return std::clamp(w, -d.max_turn_rate, d.max_turn_rate);
  };
  const double omega = tracked_turn(error);

  // Limits on v, then the braking form of the safety filter: of the speeds between braking and the tracked one,
  // the furthest from braking whose arc, and the stopping path after it, keep every share.
  const double dv = d.max_acceleration * dt;
  double lo = d.reverse ? -p.max_speed : 0.0, hi = p.max_speed;
  if (dv < kUnlimited) {
    lo = std::max(lo, s.speed - dv);
    hi = std::min(hi, s.speed + dv);
  }
  v = std::clamp(v, lo, hi);
  const double braking = towardZero(s.speed, dv);
  const TravelLimits& limits = travelLimits(p, stoppingDistance(p, s, dt), sensing);
  if (!p.safety || !turnsWithPose(p)) {  // a disc: turning moves no point of it
    const auto feasible = [&](double t) {
      const double speed = braking + t * (v - braking);
      MotionState probe = s;
      Vec3 at = Vec3::Zero();
      const Vec3 step = advance(p, Vec3(speed, omega, 0.0), dt, at, probe);
      const auto no_reach_gained = [](const Vec3&) { return ReachGain{}; };
      return limits.allowTurning(step, std::abs(speed) * dt, stopFrom(p, std::abs(speed), dt), omega * dt, 0.0,
                                 no_reach_gained);
    };
    const double speed = braking + largestFeasible(feasible) * (v - braking);
    return Vec3(std::clamp(speed, std::min(braking, v), std::max(braking, v)), omega, 0.0);  // no ulp past either end
  }
  // A capsule or box turns with the pose, and its turn may itself be what a gap forbids. From braking in both
  // speed and turn rate: first the furthest turn toward the tracked one whose sweep keeps every share, then, with
  // it, the furthest speed toward the tracked one. Where the heading is more than a quarter turn off and the turn
  // is held, it turns the other way round if that goes further, and keeps that sense while it is that far off.
  const double braking_turn = towardZero(s.turn_rate, dw);
  const double reach = coreReach(p.shape);
  const Outline outline = outlineOf(p.shape, p.radius, Vec3::Zero(), shapeHeading(p, s.heading));
  const TurningCore core{outline};
  const auto allowed = [&](const Vec3& pair) {
    MotionState probe = s;
    Vec3 at = Vec3::Zero();
    const Vec3 step = advance(p, pair, dt, at, probe);
    const double angle = pair.y() * dt, c = std::cos(angle), sn = std::sin(angle);
    return limits.allowTurning(step, std::abs(pair.x()) * dt, stoppingDistance(p, probe, dt), angle, reach,
                               [&](const Vec3& normal) { return core.gain(normal, angle, c, sn); });
  };
  const auto between = [](double from, double to, double t) {
    return std::clamp(from + t * (to - from), std::min(from, to), std::max(from, to));  // no ulp past either end
  };
  const auto furthest_turn = [&](double speed, double to) {
    return between(braking_turn, to, largestFeasible([&](double t) {
                     return allowed(Vec3(speed, between(braking_turn, to, t), 0.0));
                   }));
  };
  const auto furthest_speed = [&](double turn) {
    return between(braking, v, largestFeasible([&](double t) { return allowed(Vec3(between(braking, v, t), turn, 0.0)); }));
  };
  const double long_way = tracked_turn(error - std::copysign(2.0 * kPi, error));
  const bool far_off = std::abs(error) > 0.5 * kPi;
  double to_turn = far_off && s.turn_rate * error < 0.0 ? long_way : omega;
  double turn = furthest_turn(braking, to_turn);
  if (far_off && 2.0 * std::abs(turn - braking_turn) < std::abs(to_turn - braking_turn)) {  // held: the other way
    const double other_way = to_turn == omega ? long_way : omega;
    const double other = furthest_turn(braking, other_way);
    if (std::abs(other - braking_turn) > std::abs(turn - braking_turn)) {
      turn = other;
      to_turn = other_way;
    }
  }
  double speed = furthest_speed(turn);
  if (2.0 * std::abs(speed - braking) < std::abs(v - braking)) {  // the turn took the room: drive first, then turn
    const double drive = furthest_speed(braking_turn);
    if (std::abs(drive - braking) > std::abs(speed - braking)) {
      speed = drive;
      turn = furthest_turn(drive, to_turn);
    }
  }
  return Vec3(speed, turn, 0.0);
}

Vec3 actuateDoubleIntegrator(const AgentParams& p, const MotionState& s, const Vec3& desired,
                             const Sensing& sensing, double dt) {
  const DynamicsParams& d = p.dynamics;
  // Tracking (docs/design.md): the acceleration that reaches u in one step, saturated at max_acceleration.
  Vec3 accel = (desired - s.velocity) / dt;
  if (accel.norm() > d.max_acceleration) accel *= d.max_acceleration / accel.norm();
  const Vec3 nominal = s.velocity + accel * dt;  // the velocity at the end of the step
  const double speed = s.velocity.norm();
  const double dv = std::min(speed, d.max_acceleration * dt);
  const Vec3 braking = speed > 0.0 ? Vec3(s.velocity * (1.0 - dv / speed)) : Vec3(Vec3::Zero());
  const TravelLimits& limits = travelLimits(p, stopFrom(p, speed, dt), sensing);
  // Along the segment from braking (feasible: its step and stopping path stay within the present stopping path)
  // toward the nominal end velocity w, the furthest w whose step, dt (v + w) / 2, and stopping path keep every share.
  // Braking and a saturated nominal lie on the sphere |w - v| = a_max dt: a tolerance keeps rounding off it.
  const double reach = d.max_acceleration * dt * (1.0 + 1e-12);
  const auto feasible = [&](double t) {
    const Vec3 w = braking + t * (nominal - braking);
    const Vec3 step = 0.5 * dt * (s.velocity + w);
    return w.norm() <= p.max_speed && (w - s.velocity).norm() <= reach &&
           limits.allow(step, step.norm(), stopFrom(p, w.norm(), dt));
  };
  const Vec3 w = braking + largestFeasible(feasible) * (nominal - braking);
  Vec3 command = (w - s.velocity) / dt;
  if (command.norm() > d.max_acceleration) command *= d.max_acceleration / command.norm();
  while (command.norm() > d.max_acceleration) command *= std::nextafter(1.0, 0.0);  // a last ulp or two
  return command;
}

}  // namespace

const char* modelName(DynamicsKind kind) {
  switch (kind) {
    case DynamicsKind::Unicycle: return "unicycle";
    case DynamicsKind::DoubleIntegrator: return "double_integrator";
    case DynamicsKind::SingleIntegrator: break;
  }
  return "single_integrator";
}

bool modelNamed(const std::string& name, DynamicsKind& kind) {
  for (DynamicsKind k : {DynamicsKind::SingleIntegrator, DynamicsKind::Unicycle, DynamicsKind::DoubleIntegrator})
    if (name == modelName(k)) {
      kind = k;
      return true;
    }
  return false;
}

MotionState initialMotion(const AgentParams& params) {
  MotionState s;
  s.heading = wrapAngle(params.dynamics.heading);
  return s;
}

double stoppingDistance(const AgentParams& params, const MotionState& state, double dt) {
  if (!hasInertia(params)) return 0.0;  // every body of every step asks: no norm for a single integrator
  if (params.dynamics.kind == DynamicsKind::Unicycle)
    return stopFrom(params, std::abs(state.speed), dt) + sweepWhileSlowing(params, state.turn_rate, dt);
  return stopFrom(params, state.velocity.norm(), dt);
}

Vec3 actuate(const AgentParams& params, const MotionState& state, const Vec3& desired, const Sensing& sensing,
             double dt) {
  switch (params.dynamics.kind) {
    case DynamicsKind::SingleIntegrator: return desired;
    case DynamicsKind::Unicycle: return actuateUnicycle(params, state, desired, sensing, dt);
    case DynamicsKind::DoubleIntegrator: return actuateDoubleIntegrator(params, state, desired, sensing, dt);
  }
  return desired;
}

Vec3 brakingCommand(const AgentParams& params, const MotionState& state, double dt) {
  const DynamicsParams& d = params.dynamics;
  switch (d.kind) {
    case DynamicsKind::SingleIntegrator: break;
    case DynamicsKind::Unicycle:
      return Vec3(towardZero(state.speed, d.max_acceleration * dt),
                  towardZero(state.turn_rate, d.max_angular_acceleration * dt), 0.0);
    case DynamicsKind::DoubleIntegrator: {
      const double speed = state.velocity.norm();
      if (speed == 0.0) break;
      return -state.velocity * (std::min(speed, d.max_acceleration * dt) / (speed * dt));
    }
  }
  return Vec3::Zero();
}

std::string actuationFault(const AgentParams& params, const MotionState& state, const Vec3& command, double dt) {
  const DynamicsParams& d = params.dynamics;
  std::string fault;
  // Within `limit`, with room for rounding in the limits' own arithmetic.
  const auto within = [&](double value, double limit, const char* what) {
    if (fault.empty() && !(std::abs(value) <= limit * (1.0 + 1e-9) + 1e-12))
      fault = std::string(what) + " beyond its limit " + detail::showNumber(limit) + " (got " + detail::showNumber(value) + ")";
  };
  switch (d.kind) {
    case DynamicsKind::SingleIntegrator: break;
    case DynamicsKind::Unicycle:
      if (command.z() != 0.0) fault = "a unicycle's command has no third component (got " + detail::showNumber(command.z()) + ")";
      if (fault.empty() && !d.reverse && command.x() < 0.0)
        fault = "speed backwards, and reverse is false (got " + detail::showNumber(command.x()) + ")";
      within(command.x(), params.max_speed, "speed");
      within(command.y(), d.max_turn_rate, "turn rate");
      within(command.x() - state.speed, d.max_acceleration * dt, "speed change in one step");
      within(command.y() - state.turn_rate, d.max_angular_acceleration * dt, "turn-rate change in one step");
      break;
    case DynamicsKind::DoubleIntegrator:
      within(command.norm(), d.max_acceleration, "acceleration");
      within((state.velocity + command * dt).norm(), params.max_speed, "speed after the step");
      break;
  }
  return fault;
}

Vec3 advance(const AgentParams& params, const Vec3& command, double dt, Vec3& position, MotionState& state) {
  Vec3 dx = Vec3::Zero();
  switch (params.dynamics.kind) {
    case DynamicsKind::SingleIntegrator:
      dx = command * dt;
      state.velocity = command;
      break;
    case DynamicsKind::Unicycle: {
      const double v = command.x(), omega = command.y(), theta = state.heading, turned = theta + omega * dt;
      // The chord of the arc of a held (v, omega): along the mean heading, v dt sinc(omega dt / 2) long (exact, and
      // stable as omega goes to 0).
      const double half = 0.5 * omega * dt;
      const double sinc = std::abs(half) < 1e-4 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
      dx = Vec3(v * dt * sinc * std::cos(theta + half), v * dt * sinc * std::sin(theta + half), 0.0);
      state.speed = v;
      state.turn_rate = omega;
      state.heading = wrapAngle(turned);
      state.velocity = Vec3(v * std::cos(state.heading), v * std::sin(state.heading), 0.0);
      break;
    }
    case DynamicsKind::DoubleIntegrator:
      dx = (state.velocity + 0.5 * dt * command) * dt;
      state.velocity += dt * command;
      break;
  }
  position += dx;
  return dx;
}

}  // namespace swirl
