#include "swirl/controller.hpp"

namespace swirl {

Command computeCommand(const AgentParams& params, const Vec3& x, const Sensing& sensing,
                       const PurposeField* purpose_override) {
  Command cmd;
  cmd.ug = purpose_override ? purpose_override->velocity(x) : purposeField(params.purpose, x, params.goal);

  if (params.cooperative) {
    CrfParams crf = params.crf;
    if (!params.circulation) crf.kt = 0.0;
    for (const NeighbourObservation& n : sensing.neighbours) {
      const Vec3 d = -n.offset;  // x_i - x_j
      const double sigma = weight(params.weight, d.norm(), params.radius + n.radius);
      const CrfTerms t = conflictField(crf, d, sigma);
      cmd.ucr += t.radial;
      cmd.uct += t.tangential;
    }
  }

  for (const BoundaryObservation& b : sensing.boundary) {
    const double gap = -b.offset.dot(b.normal) - params.radius;  // surface-to-boundary, negative in penetration
    cmd.uo += obstacleGuard(params.guard, gap, b.normal);
  }

  cmd.u = cmd.ug + cmd.ucr + cmd.uct + cmd.uo;
  if (params.cooperative && params.weight.contact == ContactWeight::Barrier) {
    // Inside contact the barrier's push grows only linearly with depth, so a saturated PRF and a crowd behind can
    // outweigh it against a body that does not give way (a dead or non-cooperative agent), and press in (the
    // soak's finding, scenarios/findings/still-body-pressed.yaml). So no part of u may point into a disc this
    // agent overlaps. The removed part is booked to the radial CRF, so u stays the sum of its terms.
    for (int pass = 0; pass < 32; ++pass) {  // cyclic projections: several contacts settle in a few passes
      bool clear = true;
      for (const NeighbourObservation& n : sensing.neighbours) {
        const double r = n.offset.norm();
        if (r <= 0.0 || r >= params.radius + n.radius) continue;  // not in contact
        const Vec3 towards = n.offset / r;
        const double inward = cmd.u.dot(towards);
        if (inward <= 1e-12) continue;
        cmd.u -= inward * towards;
        cmd.ucr -= inward * towards;
        clear = false;
      }
      if (clear) break;
    }
  }
  const double speed = cmd.u.norm();
  if (speed > params.max_speed) cmd.u *= params.max_speed / speed;
  return cmd;
}

}  // namespace swirl
