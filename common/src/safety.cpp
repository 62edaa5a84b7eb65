#include "swirl/safety.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swirl {

namespace {

constexpr double kSlack = 1e-12;  // relative: a bound met within this counts as met; normals closer to parallel
                                  // than this have no line in common

Vec3 clipToBall(const Vec3& v, double cap) {
  const double n = v.norm();
  return n > cap ? Vec3(v * (cap / n)) : v;
}

bool met(const VelocityBound& b, const Vec3& u, double scale) { return b.normal.dot(u) <= b.bound + kSlack * scale; }

/// The point nearest to `target` on the line p + t w (|w| = 1, p . w = 0) with |u| <= cap and bounds[0, count).
bool nearestOnLine(const Vec3& p, const Vec3& w, const Vec3& target, double cap,
                   const std::vector<VelocityBound>& bounds, std::size_t count, double scale, Vec3& out) {
  const double reach2 = cap * cap - p.squaredNorm();
  if (reach2 < -kSlack * scale * scale) return false;
  const double reach = std::sqrt(std::max(0.0, reach2));
  double lo = -reach, hi = reach;
  for (std::size_t k = 0; k < count; ++k) {
    const double along = bounds[k].normal.dot(w);
    const double room = bounds[k].bound - bounds[k].normal.dot(p);
    if (std::abs(along) <= kSlack) {
      if (room < -kSlack * scale) return false;
      continue;
    }
    if (along > 0.0) {
      hi = std::min(hi, room / along);
    } else {
      lo = std::max(lo, room / along);
    }
  }
  if (lo > hi + kSlack * scale) return false;
  out = p + std::clamp(w.dot(target - p), lo, std::max(lo, hi)) * w;
  return true;
}

/// The point nearest to `target` on the plane of bounds[k] (met with equality) with |u| <= cap and bounds[0, k).
bool nearestOnPlane(std::size_t k, const Vec3& target, double cap, const std::vector<VelocityBound>& bounds,
                    double scale, Vec3& out) {
  const Vec3& n = bounds[k].normal;
  const double b = bounds[k].bound;
  const double radius2 = cap * cap - b * b;  // the ball meets the plane in a disc about b n
  if (radius2 < -kSlack * scale * scale) return false;
  Vec3 u = b * n + clipToBall(target - n.dot(target) * n, std::sqrt(std::max(0.0, radius2)));
  for (std::size_t l = 0; l < k; ++l) {
    if (met(bounds[l], u, scale)) continue;
    // The optimum moves onto the line where both planes meet.
    const Vec3& m = bounds[l].normal;
    const Vec3 cross = n.cross(m);
    const double sine = cross.norm();
    if (sine <= kSlack) return false;
    const double c = n.dot(m);
    const double det = 1.0 - c * c;
    const Vec3 p = ((b - c * bounds[l].bound) * n + (bounds[l].bound - c * b) * m) / det;
    if (!nearestOnLine(p, cross / sine, target, cap, bounds, l, scale, u)) return false;
  }
  out = u;
  return true;
}

}  // namespace

Vec3 nearestFeasibleVelocity(const Vec3& nominal, double cap, const std::vector<VelocityBound>& bounds) {
  const double scale = std::max({1.0, nominal.norm(), std::isfinite(cap) ? cap : 0.0});
  Vec3 u = clipToBall(nominal, cap);
  // Seidel's incremental rule: when the optimum so far breaks bound k, the new optimum lies on bound k's plane.
  for (std::size_t k = 0; k < bounds.size(); ++k) {
    if (met(bounds[k], u, scale)) continue;
    if (!nearestOnPlane(k, nominal, cap, bounds, scale, u)) {
      u = clipToBall(nominal, cap);  // only where rounding made the planes inconsistent: shrunk below
      break;
    }
  }
  // A bound still broken beyond rounding (only after inconsistent planes): shrink u towards 0, which meets every
  // bound. What rounding leaves (below kSlack scale, far below kSafetyMargin / dt) is covered by the margin.
  double shrink = 1.0;
  for (const VelocityBound& b : bounds) {
    const double a = b.normal.dot(u);
    if (a > b.bound + kSlack * scale) shrink = std::min(shrink, b.bound / a);
  }
  u *= shrink;
  return clipToBall(u, cap);
}

VelocityBound neighbourBound(const Vec3& offset, double contact_distance, double dt) {
  const double r = offset.norm();
  return gapBound(r > 0.0 ? Vec3(offset / r) : Vec3(Vec3::UnitX()), r - contact_distance, dt);
}

VelocityBound gapBound(const Vec3& towards, double gap, double dt) {
  if (dt <= 0.0) return {towards, gap > 0.0 ? std::numeric_limits<double>::infinity() : 0.0};
  return {towards, std::max(0.0, (gap - kSafetyMargin) / (2.0 * dt))};
}

VelocityBound boundaryBound(const Vec3& normal, double gap, double dt) {
  if (dt <= 0.0) return {-normal, gap > 0.0 ? std::numeric_limits<double>::infinity() : 0.0};
  return {-normal, std::max(0.0, (gap - kSafetyMargin) / dt)};
}

}  // namespace swirl
