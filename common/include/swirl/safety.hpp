#pragma once
// The discrete-time safety filter: the velocity nearest to the controller's nominal u that cannot make an overlap
// in one Euler step of dt, from the agent's own sensing only (docs/design.md, "Safety by construction").
// Units: metres, seconds, metres per second. Frame: world.

#include "swirl/geometry.hpp"

#include <vector>

namespace swirl {

/// One linear bound on the velocity: normal . u <= bound, with |normal| = 1 and bound >= 0 [m/s].
struct VelocityBound {
  Vec3 normal;
  double bound;
};

/// The point of {u : |u| <= cap, normal_k . u <= bound_k for every k} nearest to `nominal`.
/// Every bound is >= 0, so u = 0 is feasible and the answer always exists. Solved exactly by an incremental
/// (Seidel-style) active-set recursion: 3-D to a plane to a line, each a closed form, in the order given, with no
/// iteration limit. A 2-D problem (nominal and normals in the z = 0 plane) stays in that plane. The answer is
/// checked against every bound at the end and shrunk towards 0 where rounding left it outside, so it is always
/// feasible.
Vec3 nearestFeasibleVelocity(const Vec3& nominal, double cap, const std::vector<VelocityBound>& bounds);

/// A gap kept free of rounding: a step never closes more than gap - kSafetyMargin [m].
inline constexpr double kSafetyMargin = 1e-6;

/// The bound that lets agent i close at most half of the surface gap to a neighbour in one step of dt:
/// (x_j - x_i)/|x_j - x_i| . u <= (gap - margin) / (2 dt), or <= 0 from contact (the neighbour takes the other
/// half), with `offset` = x_j - x_i and gap = |offset| - contact_distance (rho_i + rho_j). dt = 0 is continuous
/// time: only a neighbour in contact bounds u.
VelocityBound neighbourBound(const Vec3& offset, double contact_distance, double dt);

/// The same half-the-gap bound along a unit direction `towards` the neighbour with a given surface gap: for bodies
/// that are not both discs, the nearest-point normal and the gap between their outlines (shape.hpp). Two convex
/// bodies that translate close the gap by at most the relative velocity along that normal (docs/design.md).
VelocityBound gapBound(const Vec3& towards, double gap, double dt);

/// The bound that keeps the agent out of the supporting half-space of a convex obstacle at its nearest boundary
/// point: -normal . u <= (gap - margin) / dt, `normal` out of the obstacle.
VelocityBound boundaryBound(const Vec3& normal, double gap, double dt);

}  // namespace swirl
