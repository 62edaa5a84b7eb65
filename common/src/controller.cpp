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
  const double speed = cmd.u.norm();
  if (speed > params.max_speed) cmd.u *= params.max_speed / speed;
  return cmd;
}

}  // namespace swirl
