#include "swirl/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swirl {
namespace {

BoundaryQuery querySphere(const Sphere& s, const Vec3& x) {
  Vec3 d = x - s.center;
  const double r = d.norm();
  Vec3 n = r > 0.0 ? Vec3(d / r) : Vec3(Vec3::UnitX());
  return {s.center + n * s.radius, n, r - s.radius};
}

BoundaryQuery queryBox(const Box& b, const Vec3& x) {
  const Vec3 clamped = x.cwiseMax(b.min).cwiseMin(b.max);
  const Vec3 d = x - clamped;
  const double outside = d.norm();
  if (outside > 0.0) return {clamped, d / outside, outside};
  // Inside: the nearest face wins.
  double best = std::numeric_limits<double>::infinity();
  BoundaryQuery q{x, Vec3::UnitX(), 0.0};
  for (int axis = 0; axis < 3; ++axis) {
    const double to_min = x[axis] - b.min[axis];
    const double to_max = b.max[axis] - x[axis];
    if (to_min < best) {
      best = to_min;
      q.point = x;
      q.point[axis] = b.min[axis];
      q.normal = -Vec3::Unit(axis);
    }
    if (to_max < best) {
      best = to_max;
      q.point = x;
      q.point[axis] = b.max[axis];
      q.normal = Vec3::Unit(axis);
    }
  }
  q.signed_distance = -best;
  return q;
}

BoundaryQuery queryPolygon(const ConvexPolygon& poly, const Vec3& x3) {
  const Eigen::Vector2d x = x3.head<2>();
  const std::size_t n = poly.vertices.size();
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d best_point = x;
  bool inside = true;
  double max_edge_distance = -std::numeric_limits<double>::infinity();  // signed, for the inside case
  Eigen::Vector2d inside_normal = Eigen::Vector2d::UnitX();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = poly.vertices[i].head<2>();
    const Eigen::Vector2d b = poly.vertices[(i + 1) % n].head<2>();
    const Eigen::Vector2d e = b - a;
    const Eigen::Vector2d outward(e.y(), -e.x());  // counter-clockwise: the right-hand normal points out
    const Eigen::Vector2d unit_out = outward.normalized();
    const double edge_distance = (x - a).dot(unit_out);
    if (edge_distance > 0.0) inside = false;
    if (edge_distance > max_edge_distance) {
      max_edge_distance = edge_distance;
      inside_normal = unit_out;
    }
    const double t = std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d p = a + t * e;
    const double dist = (x - p).norm();
    if (dist < best) {
      best = dist;
      best_point = p;
    }
  }
  BoundaryQuery q;
  q.point = Vec3(best_point.x(), best_point.y(), x3.z());
  if (inside) {
    q.signed_distance = max_edge_distance;  // <= 0
    q.point = Vec3(x.x(), x.y(), x3.z()) - max_edge_distance * Vec3(inside_normal.x(), inside_normal.y(), 0.0);
    q.normal = Vec3(inside_normal.x(), inside_normal.y(), 0.0);
  } else {
    q.signed_distance = best;
    const Eigen::Vector2d d = (x - best_point) / best;
    q.normal = Vec3(d.x(), d.y(), 0.0);
  }
  return q;
}

BoundaryQuery queryHalfSpace(const HalfSpace& h, const Vec3& x) {
  const double sd = (x - h.point).dot(h.normal);
  return {x - sd * h.normal, h.normal, sd};
}

}  // namespace

BoundaryQuery nearestBoundary(const Obstacle& obstacle, const Vec3& x) {
  struct Visitor {
    const Vec3& x;
    BoundaryQuery operator()(const Sphere& s) const { return querySphere(s, x); }
    BoundaryQuery operator()(const Box& b) const { return queryBox(b, x); }
    BoundaryQuery operator()(const ConvexPolygon& p) const { return queryPolygon(p, x); }
    BoundaryQuery operator()(const HalfSpace& h) const { return queryHalfSpace(h, x); }
  };
  return std::visit(Visitor{x}, obstacle);
}

}  // namespace swirl
