#pragma once
// Static obstacles (the forbidden regions O of the paper, section III) and their boundary queries.
// Everything is in the world frame, in metres. 2-D scenes live in the z = 0 plane.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <variant>
#include <vector>

namespace swirl {

using Vec3 = Eigen::Vector3d;

/// A disc (2-D) or a ball (3-D).
struct Sphere {
  Vec3 center = Vec3::Zero();
  double radius = 1.0;
};

/// An axis-aligned box. In 2-D scenes the loader gives it the z-range [-1, 1].
struct Box {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
};

/// A convex polygon in the z = 0 plane, counter-clockwise (2-D scenes only). It is an infinite prism along z.
struct ConvexPolygon {
  std::vector<Vec3> vertices;
};

/// A wall: the obstacle is every x with (x - point) . normal < 0; `normal` is a unit vector into free space.
struct HalfSpace {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitY();
};

using Obstacle = std::variant<Sphere, Box, ConvexPolygon, HalfSpace>;

/// The nearest point of an obstacle's boundary (Gamma) to a query point x.
struct BoundaryQuery {
  Vec3 point;             ///< nearest boundary point, world frame [m]
  Vec3 normal;            ///< unit normal at `point`, out of the obstacle (towards x when x is outside) [-]
  double signed_distance; ///< distance from x to the boundary; negative when x is inside the obstacle [m]
};

/// Exact nearest-boundary query for every obstacle kind.
/// | case            | point                        | signed_distance |
/// |-----------------|------------------------------|-----------------|
/// | x outside       | nearest point of the surface | > 0             |
/// | x on the surface| x                            | 0               |
/// | x inside        | nearest point of the surface | < 0 (depth)     |
/// At the exact centre of a sphere (no unique answer) the normal is +x.
BoundaryQuery nearestBoundary(const Obstacle& obstacle, const Vec3& x);

/// True when a ball of `radius` at `x` intersects the obstacle (touching counts).
inline bool ballHitsObstacle(const Obstacle& obstacle, const Vec3& x, double radius) {
  return nearestBoundary(obstacle, x).signed_distance <= radius;
}

}  // namespace swirl
