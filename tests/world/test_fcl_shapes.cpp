// The outlines of shape.hpp against FCL's own narrowphase: the 2-D gap of two bodies is the 3-D distance of their
// FCL shapes laid in the z = 0 plane (fcl_shapes.hpp), and an overlap is an FCL collision.
#include "swirl/fcl_shapes.hpp"
#include "swirl/shape.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

namespace swirl {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(FclShapes, GapsAndOverlapsAgreeWithFcl) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> place(-2.5, 2.5), turn(-kPi, kPi), size(0.1, 1.5);
  std::uniform_int_distribution<int> kind(0, 2);
  const auto draw = [&]() {
    ShapeParams s;
    s.kind = static_cast<ShapeKind>(kind(rng));
    s.radius = size(rng) / 2;
    s.length = size(rng);
    s.width = size(rng);
    return s;
  };
  int apart = 0, overlapping = 0;
  for (int k = 0; k < 2000; ++k) {
    const ShapeParams sa = draw(), sb = draw();
    const double ra = size(rng) / 2, rb = size(rng) / 2, ha = turn(rng), hb = turn(rng);
    const Vec3 xa(place(rng), place(rng), 0), xb(place(rng), place(rng), 0);
    const double gap = nearestPoints(outlineOf(sa, ra, xa, ha), outlineOf(sb, rb, xb, hb)).gap;
    const FclPlaced a = fclBody(sa, ra, xa, ha), b = fclBody(sb, rb, xb, hb);
    fcl::CollisionRequestd collision_request;
    fcl::CollisionResultd collision;
    fcl::collide(a.geometry.get(), a.pose, b.geometry.get(), b.pose, collision_request, collision);
    if (gap > 1e-6) {
      ++apart;
      EXPECT_FALSE(collision.isCollision()) << k << ": gap " << gap;
      fcl::DistanceRequestd request;
      request.gjk_solver_type = fcl::GST_INDEP;
      request.distance_tolerance = 1e-9;
      fcl::DistanceResultd distance;
      fcl::distance(a.geometry.get(), a.pose, b.geometry.get(), b.pose, request, distance);
      EXPECT_NEAR(distance.min_distance, gap, 1e-6) << k;
    } else if (gap < -1e-6) {
      ++overlapping;
      EXPECT_TRUE(collision.isCollision()) << k << ": gap " << gap;
    }
  }
  EXPECT_GT(apart, 500);
  EXPECT_GT(overlapping, 150);
}

}  // namespace
}  // namespace swirl
