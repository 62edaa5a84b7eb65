#include "swirl/fields.hpp"

#include <cmath>

namespace swirl {

double weight(const WeightParams& params, double centre_distance, double contact_distance) {
  const double s = centre_distance - contact_distance;  // surface gap [m]
  if (s < 0.0) {
    return params.contact == ContactWeight::Barrier ? 1.0 - s / params.delta : 0.0;
  }
  switch (params.profile) {
    case WeightProfile::Linear:
      return s < params.delta ? 1.0 - s / params.delta : 0.0;
    case WeightProfile::Sinusoidal:
      return s < params.delta ? 0.5 * (std::cos(M_PI * s / params.delta) + 1.0) : 0.0;
    case WeightProfile::Exponential: {
      if (s >= params.cutoff) return 0.0;
      const double alpha = std::log(params.beta) / params.delta;
      const double edge = std::exp(alpha * params.cutoff);
      return (std::exp(alpha * s) - edge) / (1.0 - edge);
    }
  }
  return 0.0;
}

CrfTerms conflictField(const CrfParams& params, const Vec3& d, double sigma) {
  CrfTerms terms;
  if (sigma == 0.0) return terms;
  const Vec3 rd = circulate(params.axis, d);
  if (params.form == CrfForm::Linear) {
    terms.radial = sigma * params.kr * d;
    terms.tangential = sigma * params.kt * rd;
    return terms;
  }
  const double dn = d.norm();
  const double rn = rd.norm();
  if (dn > 0.0) terms.radial = sigma * params.kr * d / dn;
  if (rn > 1e-12 * dn && rn > 0.0) terms.tangential = sigma * params.kt * rd / rn;
  return terms;
}

Vec3 purposeField(const PurposeParams& params, const Vec3& x, const Vec3& goal) {
  switch (params.kind) {
    case PurposeKind::Attractor: {
      Vec3 ug = params.kg * (goal - x);
      const double speed = ug.norm();
      if (speed > params.max_speed) ug *= params.max_speed / speed;
      return ug;
    }
    case PurposeKind::Constant:
      return params.velocity;
    case PurposeKind::Harmonic:
      break;  // served by a HarmonicPlanner (planner.hpp), passed to computeCommand as the override
  }
  return Vec3::Zero();
}

Vec3 obstacleGuard(const GuardParams& params, double gap, const Vec3& normal) {
  if (gap >= params.epsilon) return Vec3::Zero();
  return params.gain * (params.epsilon - gap) * normal;
}

}  // namespace swirl
