#include "swirl/geometry.hpp"

#include <gtest/gtest.h>

namespace swirl {
namespace {

TEST(Geometry, SphereOutsideInsideAndCentre) {
  const Sphere s{Vec3(1, 0, 0), 2.0};
  BoundaryQuery q = nearestBoundary(s, Vec3(5, 0, 0));
  EXPECT_DOUBLE_EQ(q.signed_distance, 2.0);
  EXPECT_TRUE(q.point.isApprox(Vec3(3, 0, 0)));
  EXPECT_TRUE(q.normal.isApprox(Vec3(1, 0, 0)));
  q = nearestBoundary(s, Vec3(1, 0.5, 0));
  EXPECT_DOUBLE_EQ(q.signed_distance, -1.5);
  EXPECT_TRUE(q.point.isApprox(Vec3(1, 2, 0)));
  q = nearestBoundary(s, Vec3(1, 0, 0));
  EXPECT_DOUBLE_EQ(q.signed_distance, -2.0);
}

TEST(Geometry, BoxOutsideCornerAndInside) {
  const Box b{Vec3(0, 0, -1), Vec3(2, 1, 1)};
  BoundaryQuery q = nearestBoundary(b, Vec3(5, 5, 0));
  EXPECT_DOUBLE_EQ(q.signed_distance, 5.0);  // 3-4-5 to the corner (2, 1)
  EXPECT_TRUE(q.point.isApprox(Vec3(2, 1, 0)));
  q = nearestBoundary(b, Vec3(1.8, 0.5, 0));
  EXPECT_NEAR(q.signed_distance, -0.2, 1e-12);
  EXPECT_TRUE(q.normal.isApprox(Vec3(1, 0, 0)));
  EXPECT_NEAR(q.point.x(), 2.0, 1e-12);
}

TEST(Geometry, PolygonMatchesBoxOfSameShape) {
  const ConvexPolygon p{{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(0, 1, 0)}};
  const Box b{Vec3(0, 0, -1), Vec3(2, 1, 1)};
  for (const Vec3& x : {Vec3(5, 5, 0), Vec3(-1, 0.5, 0), Vec3(1.8, 0.5, 0), Vec3(1, 0.9, 0), Vec3(0.3, -2, 0)}) {
    const BoundaryQuery qp = nearestBoundary(p, x);
    const BoundaryQuery qb = nearestBoundary(b, x);
    EXPECT_NEAR(qp.signed_distance, qb.signed_distance, 1e-12) << x.transpose();
    EXPECT_TRUE(qp.point.isApprox(qb.point, 1e-12)) << x.transpose();
    EXPECT_TRUE(qp.normal.isApprox(qb.normal, 1e-12)) << x.transpose();
  }
}

TEST(Geometry, HalfSpaceIsSignedPlaneDistance) {
  const HalfSpace wall{Vec3(0, 3, 0), Vec3(0, -1, 0)};  // the obstacle is y > 3
  BoundaryQuery q = nearestBoundary(wall, Vec3(4, 1, 0));
  EXPECT_DOUBLE_EQ(q.signed_distance, 2.0);
  EXPECT_TRUE(q.point.isApprox(Vec3(4, 3, 0)));
  q = nearestBoundary(wall, Vec3(0, 3.5, 0));
  EXPECT_DOUBLE_EQ(q.signed_distance, -0.5);
  EXPECT_TRUE(ballHitsObstacle(wall, Vec3(0, 2.5, 0), 0.6));
  EXPECT_FALSE(ballHitsObstacle(wall, Vec3(0, 2.5, 0), 0.4));
}

}  // namespace
}  // namespace swirl
