#pragma once
// Body shapes beyond the disc (2-D): a capsule and a box, each the convex hull of a small core (a point, a segment
// or a rectangle) swept by a disc. Exact nearest points and gaps between two outlines and between an outline and an
// obstacle, so the same numbers come out in-process and in the world process (docs/design.md, "Shapes").
// World frame, metres; headings in radians from +x toward +y.

#include "swirl/geometry.hpp"

#include <array>
#include <vector>

namespace swirl {

enum class ShapeKind {
  Disc,     ///< the paper's body (a ball in 3-D): its radius is AgentParams::radius
  Capsule,  ///< a segment of `length` along the heading, swept by a disc of `radius`
  Box,      ///< a rectangle of `length` along the heading and `width` across, with sharp corners
};

/// One agent's shape. Its bounding radius (the largest distance of its outline from its centre) is what the ring,
/// the target zone and eq. 23 take as the agent's radius rho_i.
struct ShapeParams {
  ShapeKind kind = ShapeKind::Disc;
  double radius = 0.0;  ///< capsule: the radius of its caps and half its width [m]
  double length = 0.0;  ///< capsule: between the caps' centres; box: along the heading [m]
  double width = 0.0;   ///< box: across the heading [m]
  /// The direction of its length [rad]: fixed, as the body translates and never turns; on a unicycle, from the
  /// robot's heading theta, with which it turns.
  double heading = 0.0;
};

/// The largest distance of the shape's outline from its centre [m]; `disc_radius` for a disc.
double boundingRadius(const ShapeParams& shape, double disc_radius);

/// The radius of the disc a shape behaves as in the conflict-resolving field along the nearest-point normal: the
/// disc's own, a capsule's cap radius, half a box's smaller side [m].
double contactRadius(const ShapeParams& shape, double disc_radius);

/// The largest distance of the shape's core from its centre [m]: 0 for a disc, half a capsule's length, half a
/// box's diagonal. Turning the body by dtheta about its centre moves no point of its core further than this times
/// |dtheta|, so the outline stays within that distance of where it was.
double coreReach(const ShapeParams& shape);

/// A convex core of 1, 2 or 4 points (a rectangle counter-clockwise), swept by a disc of `rounding`: the outline of
/// a body or of a round or box obstacle, in the z = 0 plane.
struct Outline {
  std::array<Vec3, 4> core{};
  int count = 1;
  double rounding = 0.0;
};

/// The outline of a body with `shape` (and disc radius `disc_radius`) centred at `position`, turned by `heading`.
Outline outlineOf(const ShapeParams& shape, double disc_radius, const Vec3& position, double heading);

/// Points along an outline, counter-clockwise, in the z = 0 plane: the corners of a box, or for each core point
/// an arc of `arc_points` segments of the rounding between its edges' outward normals (a full circle for a disc).
std::vector<Vec3> outlinePoints(const Outline& outline, int arc_points = 12);

/// The nearest points of two outlines. With `gap` > 0 they are apart by exactly `gap`, and `normal` is the unit
/// vector from `on_a` toward `on_b`. With `gap` <= 0 they touch or overlap: -gap is the depth along `normal`,
/// the axis that separates them soonest, oriented from a toward b; when even their cores meet, `on_a` and `on_b`
/// are both the midpoint of the cores' centres.
struct NearestPoints {
  Vec3 on_a = Vec3::Zero();
  Vec3 on_b = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();
  double gap = 0.0;
};

NearestPoints nearestPoints(const Outline& a, const Outline& b);

/// The nearest points of an outline `a` and an obstacle (2-D): `on_b` lies on the obstacle's boundary and `normal`
/// points from the body toward the obstacle.
NearestPoints nearestPoints(const Outline& a, const Obstacle& obstacle);

}  // namespace swirl
