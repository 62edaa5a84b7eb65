#pragma once
// The field terms of eq. 18: the weight sigma (eq. 43, 45), the conflict-resolving field (CRF, eq. 14-17, 43, 46),
// the purpose field (PRF, eq. 11) and the local obstacle guard (uo, eq. 28).
// Units: lengths in metres, velocities in metres per second. Frame: world.

#include "swirl/geometry.hpp"
#include "swirl/harmonic.hpp"

namespace swirl {

/// The shape of sigma over the interaction shell (eq. 45).
enum class WeightProfile { Linear, Sinusoidal, Exponential };

/// What sigma does once two discs overlap (centre distance below the sum of radii).
/// The paper's unit steps make sigma 0 there, so overlapping discs would stop repelling; the default is a barrier
/// (docs/design.md, "Reading the paper").
enum class ContactWeight {
  Barrier,  ///< default: sigma = 1 + depth/delta, growing with the overlap depth, and no part of u into a disc
            ///< the agent overlaps (controller.cpp)
  Paper,    ///< eq. 43 and 45 literally: sigma = 0 inside contact
};

struct WeightParams {
  WeightProfile profile = WeightProfile::Linear;
  ContactWeight contact = ContactWeight::Barrier;
  double delta = 1.5;  ///< width of the interaction shell beyond contact [m], > 0
  double beta = 0.05;  ///< exponential profile only: sigma at contact + delta, in (0, 1)
  double cutoff = 1.5; ///< exponential profile only: the ring width, where sensing ends [m]; the loader sets it
};

/// sigma(r) for a centre distance r [m] and contact distance rho_i + rho_j [m].
/// The onset is at contact, as in eq. 43: s = r - contact is the surface gap.
///   linear:      1 - s/delta                 for 0 <= s < delta, else 0
///   sinusoidal:  (cos(pi s/delta) + 1) / 2   for 0 <= s < delta, else 0
///   exponential: (e(s) - e(cutoff)) / (1 - e(cutoff)), e(s) = exp(ln(beta) s / delta), for 0 <= s < cutoff
///                eq. 45's exponential, shifted so that it reaches 0 where the ring ends, as eq. 15 requires
///                (sigma = 0 beyond rho'_i). Cut off without the shift, every ring exit would be a kink in the path.
///   s < 0:       1 - s/delta (Barrier) or 0 (Paper)
double weight(const WeightParams& params, double centre_distance, double contact_distance);

/// Which CRF expression is used (eq. 43/46 against eq. 15/16).
enum class CrfForm {
  Linear,  ///< eq. 43, 46: sigma * (Kr d + Kt R d), d = x_i - x_j
  Unit,    ///< eq. 15, 16: sigma * (Kr d/|d| + Kt R d/|R d|)
};

/// The common circulation sense R (eq. 16, figure 10). In 2-D it is the +90 degree rotation about +z; in 3-D it is
/// axis x d for a fixed unit axis. Both are the same map on the z = 0 plane with axis +z.
inline Vec3 circulate(const Vec3& axis, const Vec3& d) { return axis.cross(d); }

struct CrfParams {
  CrfForm form = CrfForm::Linear;
  double kr = 2.0;  ///< radial gain [1/s] (Linear) or [m/s] (Unit)
  double kt = 1.0;  ///< tangential gain, same units as kr; 0 switches circulation off
  Vec3 axis = Vec3::UnitZ();  ///< circulation axis, unit
};

/// The CRF of one neighbour, split into its radial (eq. 15) and tangential (eq. 16) parts.
struct CrfTerms {
  Vec3 radial = Vec3::Zero();
  Vec3 tangential = Vec3::Zero();
};

/// The CRF that neighbour j exerts on agent i, given d = x_i - x_j and the weight sigma.
/// The radial part is along d, the tangential part along R d, so they are orthogonal (eq. 17).
/// Where R d vanishes (3-D, d parallel to the axis) the tangential part is zero.
CrfTerms conflictField(const CrfParams& params, const Vec3& d, double sigma);

/// The PRF kinds. The harmonic field of eq. 13 plugs in through PurposeField (planner.hpp).
enum class PurposeKind { Attractor, Constant, Harmonic };

struct PurposeParams {
  PurposeKind kind = PurposeKind::Attractor;
  double kg = 0.4;                     ///< attractor gain [1/s]
  double max_speed = 1.0;              ///< attractor saturation |ug| <= max_speed [m/s]; infinity for none
  Vec3 velocity = Vec3::Zero();        ///< constant field (Case 5) [m/s]
  // The harmonic field (eq. 13): ug = min(max_speed, kg |C - x|) times the descent direction of V.
  double cell = 0.25;                  ///< grid cell [m]
  bool known_map = false;              ///< true: the obstacles are given up front; false: Gamma'_i grows by sensing
  bool neumann = false;                ///< obstacles as dV/dn = 0 (eq. 29) instead of V = 1
  HarmonicSolver solver = HarmonicSolver::Automatic;  ///< how eq. 13 is solved (docs/performance.md)
};

/// ug for the Attractor and Constant kinds: Kg (C - x), saturated, or the constant velocity.
Vec3 purposeField(const PurposeParams& params, const Vec3& x, const Vec3& goal);

/// The local obstacle guard of eq. 28: uo = alpha(g) n, alpha = gain * (epsilon - g) for g < epsilon, else 0,
/// where g is the gap between the agent's surface and the obstacle boundary [m] (negative in penetration)
/// and n is the boundary normal out of the obstacle. Case 5's rail force is gain 30, epsilon 0.
struct GuardParams {
  double gain = 30.0;    ///< [1/s]
  double epsilon = 0.1;  ///< reach of the guard beyond contact [m], >= 0
};

Vec3 obstacleGuard(const GuardParams& params, double gap, const Vec3& normal);

}  // namespace swirl
