#include "swirl/shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swirl {
namespace {

using Vec2 = Eigen::Vector2d;

/// A convex core given as points (counter-clockwise when there are 3 or more), swept by a disc of `rounding`.
struct Core {
  const Vec3* points;
  int count;
  double rounding;
  Vec2 at(int k) const { return points[k].head<2>(); }
  int edges() const { return count <= 2 ? 1 : count; }  // a point and a segment have one (degenerate) edge
  Vec2 edgeStart(int k) const { return at(k); }
  Vec2 edgeEnd(int k) const { return at(count == 1 ? 0 : (k + 1) % count); }
  Vec2 centroid() const {
    Vec2 c = Vec2::Zero();
    for (int k = 0; k < count; ++k) c += at(k);
    return c / count;
  }
};

Core coreOf(const Outline& o) { return {o.core.data(), o.count, o.rounding}; }

Vec2 closestOnSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double length2 = e.squaredNorm();
  if (length2 == 0.0) return a;
  return a + std::clamp((p - a).dot(e) / length2, 0.0, 1.0) * e;
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// True when segments [a, b] and [c, d] share a point (touching counts).
bool segmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  const auto onSegment = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // r on [p, q], given collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) && std::min(p.y(), q.y()) <= r.y() &&
           r.y() <= std::max(p.y(), q.y());
  };
  return (d1 == 0 && onSegment(a, b, c)) || (d2 == 0 && onSegment(a, b, d)) || (d3 == 0 && onSegment(c, d, a)) ||
         (d4 == 0 && onSegment(c, d, b));
}

/// True when `p` lies in the convex polygon `c` (3 or more points, counter-clockwise), boundary included.
bool contains(const Core& c, const Vec2& p) {
  if (c.count < 3) return false;
  for (int k = 0; k < c.count; ++k)
    if (cross(c.edgeEnd(k) - c.edgeStart(k), p - c.edgeStart(k)) < 0.0) return false;
  return true;
}

bool coresMeet(const Core& a, const Core& b) {
  for (int k = 0; k < a.count; ++k)
    if (contains(b, a.at(k))) return true;
  for (int k = 0; k < b.count; ++k)
    if (contains(a, b.at(k))) return true;
  for (int i = 0; i < a.edges(); ++i)
    for (int j = 0; j < b.edges(); ++j)
      if (segmentsMeet(a.edgeStart(i), a.edgeEnd(i), b.edgeStart(j), b.edgeEnd(j))) return true;
  return false;
}

NearestPoints overlapping(const Core& a, const Core& b);

/// Two cores that do not meet: their distance is reached between a point of one and an edge of the other.
NearestPoints apart(const Core& a, const Core& b) {
  double best = std::numeric_limits<double>::infinity();
  Vec2 pa = a.at(0), pb = b.at(0);
  const auto consider = [&](const Vec2& on_a, const Vec2& on_b) {
    const double d2 = (on_b - on_a).squaredNorm();
    if (d2 < best) {
      best = d2;
      pa = on_a;
      pb = on_b;
    }
  };
  for (int k = 0; k < a.count; ++k)
    for (int j = 0; j < b.edges(); ++j) consider(a.at(k), closestOnSegment(a.at(k), b.edgeStart(j), b.edgeEnd(j)));
  for (int k = 0; k < b.count; ++k)
    for (int j = 0; j < a.edges(); ++j) consider(closestOnSegment(b.at(k), a.edgeStart(j), a.edgeEnd(j)), b.at(k));
  const double distance = std::sqrt(best);
  if (distance == 0.0) return overlapping(a, b);  // touching within rounding: the depth axis names the normal
  const Vec2 n = (pb - pa) / distance;
  NearestPoints out;
  out.normal = Vec3(n.x(), n.y(), 0.0);
  out.on_a = Vec3(pa.x(), pa.y(), 0.0) + a.rounding * out.normal;
  out.on_b = Vec3(pb.x(), pb.y(), 0.0) - b.rounding * out.normal;
  out.gap = distance - (a.rounding + b.rounding);  // the same bits from either side
  return out;
}

/// Two cores that meet: the separating-axis depth over the edge normals (and, for points and segments, the
/// directions of their segments), along the axis that separates them soonest.
NearestPoints overlapping(const Core& a, const Core& b) {
  const Vec2 towards = b.centroid() - a.centroid();
  double depth = 0.0;
  Vec2 axis = towards.squaredNorm() > 0.0 ? Vec2(towards.normalized()) : Vec2::UnitX();
  bool found = false;
  const auto tryAxis = [&](Vec2 u) {
    const double length = u.norm();
    if (length == 0.0) return;
    u /= length;
    double a_lo = std::numeric_limits<double>::infinity(), a_hi = -a_lo, b_lo = a_lo, b_hi = -a_lo;
    for (int k = 0; k < a.count; ++k) {
      a_lo = std::min(a_lo, a.at(k).dot(u));
      a_hi = std::max(a_hi, a.at(k).dot(u));
    }
    for (int k = 0; k < b.count; ++k) {
      b_lo = std::min(b_lo, b.at(k).dot(u));
      b_hi = std::max(b_hi, b.at(k).dot(u));
    }
    const double forward = a_hi - b_lo, backward = b_hi - a_lo;  // depth pushing b along +u, or along -u
    const double d = std::min(forward, backward);
    if (!found || d < depth) {
      found = true;
      depth = d;
      axis = forward <= backward ? u : Vec2(-u);
    }
  };
  for (const Core* c : {&a, &b})
    for (int k = 0; k < c->edges(); ++k) {
      const Vec2 e = c->edgeEnd(k) - c->edgeStart(k);
      tryAxis(Vec2(e.y(), -e.x()));
      if (c->count == 2) tryAxis(e);
    }
  NearestPoints out;
  out.normal = Vec3(axis.x(), axis.y(), 0.0);
  const Vec2 middle = 0.5 * (a.centroid() + b.centroid());
  out.on_a = out.on_b = Vec3(middle.x(), middle.y(), 0.0);
  out.gap = -std::max(0.0, depth) - (a.rounding + b.rounding);
  return out;
}

NearestPoints nearestCores(const Core& a, const Core& b) { return coresMeet(a, b) ? overlapping(a, b) : apart(a, b); }

}  // namespace

double boundingRadius(const ShapeParams& shape, double disc_radius) {
  switch (shape.kind) {
    case ShapeKind::Disc: return disc_radius;
    case ShapeKind::Capsule: return shape.radius + 0.5 * shape.length;
    case ShapeKind::Box: return 0.5 * std::hypot(shape.length, shape.width);
  }
  return disc_radius;
}

double contactRadius(const ShapeParams& shape, double disc_radius) {
  switch (shape.kind) {
    case ShapeKind::Disc: return disc_radius;
    case ShapeKind::Capsule: return shape.radius;
    case ShapeKind::Box: return 0.5 * std::min(shape.length, shape.width);
  }
  return disc_radius;
}

double coreReach(const ShapeParams& shape) {
  switch (shape.kind) {
    case ShapeKind::Disc: return 0.0;
    case ShapeKind::Capsule: return 0.5 * shape.length;
    case ShapeKind::Box: return 0.5 * std::hypot(shape.length, shape.width);
  }
  return 0.0;
}

Outline outlineOf(const ShapeParams& shape, double disc_radius, const Vec3& position, double heading) {
  const Vec3 centre(position.x(), position.y(), 0.0);
  const Vec3 along(std::cos(heading), std::sin(heading), 0.0), across(-along.y(), along.x(), 0.0);
  Outline o;
  switch (shape.kind) {
    case ShapeKind::Disc:
      o.core[0] = centre;
      o.rounding = disc_radius;
      break;
    case ShapeKind::Capsule:
      o.count = 2;
      o.core[0] = centre - 0.5 * shape.length * along;
      o.core[1] = centre + 0.5 * shape.length * along;
      o.rounding = shape.radius;
      break;
    case ShapeKind::Box: {
      o.count = 4;
      const Vec3 l = 0.5 * shape.length * along, w = 0.5 * shape.width * across;
      o.core = {centre - l - w, centre + l - w, centre + l + w, centre - l + w};  // counter-clockwise
      break;
    }
  }
  return o;
}

std::vector<Vec3> outlinePoints(const Outline& outline, int arc_points) {
  constexpr double kTau = 6.28318530717958647692;
  std::vector<Vec3> points;
  if (outline.rounding == 0.0) {
    points.assign(outline.core.begin(), outline.core.begin() + outline.count);
    return points;
  }
  const int n = outline.count;
  for (int k = 0; k < n; ++k) {
    const Vec3& c = outline.core[k];
    // The outward normals of the edges into and out of corner k (counter-clockwise core); a lone point has none.
    double from = 0.0, sweep = kTau;
    if (n > 1) {
      const Vec3 in = c - outline.core[(k + n - 1) % n], out = outline.core[(k + 1) % n] - c;
      from = std::atan2(-in.x(), in.y());  // the right-hand normal of an edge, outward for a counter-clockwise core
      const double to = std::atan2(-out.x(), out.y());
      sweep = std::remainder(to - from, kTau);
      if (sweep <= 0.0) sweep += kTau;
      if (n == 2) sweep = kTau / 2.0;  // a segment: a half circle at each end
    }
    for (int m = 0; m <= arc_points; ++m) {
      const double a = from + sweep * m / arc_points;
      points.push_back(c + outline.rounding * Vec3(std::cos(a), std::sin(a), 0.0));
    }
  }
  return points;
}

NearestPoints nearestPoints(const Outline& a, const Outline& b) { return nearestCores(coreOf(a), coreOf(b)); }

NearestPoints nearestPoints(const Outline& a, const Obstacle& obstacle) {
  const Core body = coreOf(a);
  if (const auto* s = std::get_if<Sphere>(&obstacle)) {
    const Vec3 centre(s->center.x(), s->center.y(), 0.0);
    return nearestCores(body, {&centre, 1, s->radius});
  }
  if (const auto* box = std::get_if<Box>(&obstacle)) {
    const std::array<Vec3, 4> corners = {Vec3(box->min.x(), box->min.y(), 0), Vec3(box->max.x(), box->min.y(), 0),
                                         Vec3(box->max.x(), box->max.y(), 0), Vec3(box->min.x(), box->max.y(), 0)};
    return nearestCores(body, {corners.data(), 4, 0.0});
  }
  if (const auto* p = std::get_if<ConvexPolygon>(&obstacle))
    return nearestCores(body, {p->vertices.data(), static_cast<int>(p->vertices.size()), 0.0});
  // A wall: the nearest point of the body is its core point deepest along the wall's inward normal.
  const auto& wall = std::get<HalfSpace>(obstacle);
  const Vec3 n(wall.normal.x(), wall.normal.y(), 0.0);
  int deepest = 0;
  double least = std::numeric_limits<double>::infinity();
  for (int k = 0; k < a.count; ++k) {
    const double s = (a.core[k] - wall.point).dot(n);
    if (s < least) {
      least = s;
      deepest = k;
    }
  }
  NearestPoints out;
  out.normal = -n;
  out.on_a = a.core[deepest] - a.rounding * n;
  out.on_b = a.core[deepest] - least * n;
  out.gap = least - a.rounding;
  return out;
}

}  // namespace swirl
