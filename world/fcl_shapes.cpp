#include "swirl/fcl_shapes.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>

#include <Eigen/Geometry>

#include <vector>

namespace swirl {

fcl::Transform3d fclBodyPose(const ShapeParams& shape, const Vec3& position, double heading) {
  constexpr double kQuarterTurn = 1.57079632679489661923;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = position;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(heading, Vec3::UnitZ()).toRotationMatrix();
  switch (shape.kind) {
    case ShapeKind::Disc:
      break;
    case ShapeKind::Capsule:  // FCL's capsule lies along its local z: turn z onto x, then x onto the heading
      pose.linear() = turn * Eigen::AngleAxisd(kQuarterTurn, Vec3::UnitY()).toRotationMatrix();
      break;
    case ShapeKind::Box:
      pose.linear() = turn;
      break;
  }
  return pose;
}

FclPlaced fclBody(const ShapeParams& shape, double disc_radius, const Vec3& position, double heading) {
  FclPlaced p;
  p.pose = fclBodyPose(shape, position, heading);
  switch (shape.kind) {
    case ShapeKind::Disc:
      p.geometry = std::make_shared<fcl::Sphered>(disc_radius);
      break;
    case ShapeKind::Capsule:
      p.geometry = std::make_shared<fcl::Capsuled>(shape.radius, shape.length);
      break;
    case ShapeKind::Box:  // 2 m tall, centred on z = 0
      p.geometry = std::make_shared<fcl::Boxd>(shape.length, shape.width, 2.0);
      break;
  }
  return p;
}

FclPlaced fclObstacle(const Obstacle& o) {
  FclPlaced p;
  if (const auto* s = std::get_if<Sphere>(&o)) {
    p.pose.translation() = s->center;
    p.geometry = std::make_shared<fcl::Sphered>(s->radius);
  } else if (const auto* b = std::get_if<Box>(&o)) {
    p.pose.translation() = 0.5 * (b->min + b->max);
    p.geometry = std::make_shared<fcl::Boxd>(b->max - b->min);
  } else if (const auto* poly = std::get_if<ConvexPolygon>(&o)) {
    // The prism of the polygon over z in [-1, 1].
    auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
    const int n = static_cast<int>(poly->vertices.size());
    for (double z : {-1.0, 1.0})
      for (const Vec3& v : poly->vertices) vertices->emplace_back(v.x(), v.y(), z);
    auto faces = std::make_shared<std::vector<int>>();
    for (int k = 0; k < n; ++k) {  // the sides
      const int a = k, c = (k + 1) % n;
      faces->insert(faces->end(), {4, a, c, n + c, n + a});
    }
    faces->push_back(n);  // bottom and top
    for (int k = n - 1; k >= 0; --k) faces->push_back(k);
    faces->push_back(n);
    for (int k = 0; k < n; ++k) faces->push_back(n + k);
    p.geometry = std::make_shared<fcl::Convexd>(vertices, 2 + n, faces);
  } else if (const auto* w = std::get_if<HalfSpace>(&o)) {
    // FCL's half-space is the solid n . x <= d; the wall is (x - point) . normal < 0.
    p.geometry = std::make_shared<fcl::Halfspaced>(w->normal, w->normal.dot(w->point));
  }
  return p;
}

FclPlaced fclWallSlab(const HalfSpace& wall, const Vec3& centre, double side) {
  FclPlaced p;
  p.geometry = std::make_shared<fcl::Boxd>(side, side, side);
  const Vec3 on_plane = centre - wall.normal * (centre - wall.point).dot(wall.normal);
  p.pose.translation() = on_plane - 0.5 * side * wall.normal;
  p.pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitX(), wall.normal).toRotationMatrix();
  return p;
}

}  // namespace swirl
