#pragma once
// swirl's bodies and obstacles as FCL geometry (FCL 0.7), for FCL's own queries: the world's broadphase and the
// audit of a recorded run. A 2-D scene lies in the z = 0 plane; each 2-D shape becomes a solid whose slice at z = 0
// is that shape (a disc a sphere, a capsule a capsule with its axis in the plane, a box and a polygon prisms), so an
// FCL collision or distance between them is the 2-D one. World frame, metres, headings in radians.

#include "swirl/geometry.hpp"
#include "swirl/shape.hpp"

#include <fcl/geometry/collision_geometry.h>
#include <fcl/math/geometry.h>

#include <memory>

namespace swirl {

/// An FCL geometry and where it lies.
struct FclPlaced {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
};

/// The body with `shape` (a disc or ball of `disc_radius`) centred at `position`, its length turned by `heading`
/// about z.
FclPlaced fclBody(const ShapeParams& shape, double disc_radius, const Vec3& position, double heading);

/// An obstacle: a wall as FCL's half-space, whose infinite bounding box FCL's trees cannot hold.
FclPlaced fclObstacle(const Obstacle& obstacle);

/// A wall as a cube of side `side` whose face lies in the wall's plane, centred on the point of that plane nearest
/// `centre`. FCL 0.7 measures no distance to a half-space but a sphere's (its GJK has no support point for it, and
/// libccd's crashes), while it measures one to a box; within `side` / 2 of `centre` the cube is the wall.
FclPlaced fclWallSlab(const HalfSpace& wall, const Vec3& centre, double side);

/// The pose of a body turned by `heading` about z at `position`, for an FCL geometry made by fclBody.
fcl::Transform3d fclBodyPose(const ShapeParams& shape, const Vec3& position, double heading);

}  // namespace swirl
