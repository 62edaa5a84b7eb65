#include "swirl/controller.hpp"

#include "swirl/safety.hpp"

#include <algorithm>
#include <cmath>

namespace swirl {

namespace {

/// How far an agent on a road leans right, as a fraction of |ug| [-]: a single integrator, and a robot, which tracks
/// u with bounded turn and acceleration (a lean beyond its drive turns it toward the wall, not along the road).
constexpr double kKeepRight = 2.0;
constexpr double kRobotKeepRight = 0.5;

/// True when the agent senses a body it has seen hold still: it passes that one by circulation, on the side its
/// memory chose, and a lean to the right would hold it against the body instead.
bool sensesAStillBody(const Sensing& sensing) {
  return std::any_of(sensing.neighbours.begin(), sensing.neighbours.end(),
                     [](const NeighbourObservation& n) { return n.still; });
}

/// The safety filter's bounds below `cap`: one per sensed neighbour (none for a non-cooperative agent, which gives
/// way to nobody, as Case 4's D2) and, with `obstacles`, one per sensed boundary point. Kept for its storage: no
/// allocation per call once warm.
const std::vector<VelocityBound>& boundsBelow(const AgentParams& params, const Sensing& sensing, double dt, double cap,
                                             bool obstacles) {
  thread_local std::vector<VelocityBound> bounds;
  bounds.clear();
  const auto keep = [&](const VelocityBound& b) {
    if (b.bound < cap) bounds.push_back(b);  // a bound at or above the cap can never be met with equality
  };
  if (params.cooperative)
    for (const NeighbourObservation& n : sensing.neighbours)
      // A neighbour that cannot stop at once may still cover its stopping path toward us: half of what that
      // leaves of the gap is ours (docs/design.md, "Robots"). It is 0 for a single integrator.
      keep(n.contact >= 0 ? gapBound(sensing.contacts[n.contact].normal,
                                     sensing.contacts[n.contact].gap - n.stopping_distance, dt)
                          : neighbourBound(n.offset, params.radius + n.radius + n.stopping_distance, dt));
  if (obstacles)
    for (const BoundaryObservation& b : sensing.boundary) keep(boundaryBound(b.normal, boundaryGap(params, b), dt));
  return bounds;
}

}  // namespace

Vec3 safeVelocity(const AgentParams& params, const Vec3& nominal, const Sensing& sensing, double dt) {
  // A step must not outrun the ring: two agents closing at this cap each cover at most half its width, so a body
  // that was not sensed cannot be reached in one step.
  double cap = params.max_speed;
  if (dt > 0.0) cap = std::min(cap, std::max(0.0, params.sensing_range - kSafetyMargin) / (2.0 * dt));
  return nearestFeasibleVelocity(nominal, cap, boundsBelow(params, sensing, dt, cap, true));
}

Vec3 purposeVelocity(const AgentParams& params, const Vec3& x, const PurposeField* purpose_override) {
  return purpose_override ? purpose_override->velocity(x) : purposeField(params.purpose, x, params.goal);
}

Command computeCommand(const AgentParams& params, const Vec3& x, const Sensing& sensing,
                       const PurposeField* purpose_override, double dt, double purpose_weight) {
  Command cmd;
  cmd.ug = purpose_weight * purposeVelocity(params, x, purpose_override);

  if (params.cooperative) {
    CrfParams crf = params.crf;
    if (!params.circulation) crf.kt = 0.0;
    // How hard the purpose field still pulls, from 1 (at its cap) to 0 (at the goal) [-].
    const double urge = std::isfinite(params.purpose.max_speed) && params.purpose.max_speed > 0.0
                            ? std::min(1.0, cmd.ug.norm() / params.purpose.max_speed)
                            : 1.0;
    // Keeping right: an agent bound by a constant field (a road) leans toward the side the common circulation
    // passes on, so opposing streams take their own halves of the road before they meet (docs/design.md).
    if (params.safety && params.purpose.kind == PurposeKind::Constant && crf.kt > 0.0) {
      const bool robot = params.dynamics.kind != DynamicsKind::SingleIntegrator;
      if (robot || !sensesAStillBody(sensing))
        cmd.uct += (robot ? kRobotKeepRight : kKeepRight) * circulate(crf.axis, -cmd.ug);
    }
    const double own_contact_radius = contactRadius(params.shape, params.radius);
    for (const NeighbourObservation& n : sensing.neighbours) {
      Vec3 d = -n.offset;  // x_i - x_j
      double sigma;
      if (n.contact >= 0) {
        // Two discs of the bodies' contact radii, as far apart as the outlines, along their nearest-point normal.
        const OutlineContact& c = sensing.contacts[n.contact];
        const double contact = own_contact_radius + c.contact_radius;
        d = -std::max(0.0, c.gap + contact) * c.normal;
        sigma = weight(params.weight, c.gap + contact, contact);
      } else {
        sigma = weight(params.weight, d.norm(), params.radius + n.radius);
      }
      const CrfTerms t = conflictField(crf, d, sigma);
      if (n.still && params.safety) {
        // Passed by circulation alone, which fades with ug as the agent nears its goal: one whose goal lies next
        // to a dead body settles there instead of circling it.
        cmd.uct += urge * n.sense * t.tangential;
        continue;
      }
      cmd.ucr += t.radial;
      cmd.uct += n.sense * t.tangential;
    }
  }

  for (const BoundaryObservation& b : sensing.boundary) cmd.uo += obstacleGuard(params.guard, boundaryGap(params, b), b.normal);

  cmd.u = cmd.ug + cmd.ucr + cmd.uct + cmd.uo;
  if (params.safety) {
    cmd.u = safeVelocity(params, cmd.u, sensing, dt);
    cmd.us = cmd.u - (cmd.ug + cmd.ucr + cmd.uct + cmd.uo);
    return cmd;
  }
  if (params.weight.contact == ContactWeight::Barrier) {
    // Inside contact the barrier's push grows only linearly with depth, so a saturated PRF and a crowd behind can
    // outweigh it against a body that does not give way (a dead or non-cooperative agent), and press in
    // (scenarios/findings/still-body-pressed.yaml). So no part of u may point into a disc this agent overlaps:
    // the safety filter in continuous time (dt = 0), toward neighbours only, which leaves the paper's soft obstacle
    // guard as it is. The removed part is booked to the radial CRF, so u stays the sum of its terms.
    const Vec3 guarded =
        nearestFeasibleVelocity(cmd.u, kUnlimited, boundsBelow(params, sensing, 0.0, kUnlimited, false));
    cmd.ucr += guarded - cmd.u;
    cmd.u = guarded;
  }
  const double speed = cmd.u.norm();
  if (speed > params.max_speed) cmd.u *= params.max_speed / speed;
  return cmd;
}

}  // namespace swirl
