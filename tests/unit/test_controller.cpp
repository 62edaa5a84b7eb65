// The self-controller of eq. 18 as a whole: switches, speed limit and symmetries.
#include "swirl/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swirl {
namespace {

AgentParams agent() {
  AgentParams a;
  a.goal = Vec3(6, 1, 0);
  a.purpose.max_speed = kUnlimited;
  a.guard = GuardParams{30.0, 0.3};
  return a;
}

Sensing scene() {
  Sensing s;
  s.neighbours.push_back({Vec3(2.4, 0.3, 0), 1.0});
  s.neighbours.push_back({Vec3(-0.5, -2.6, 0), 0.8});
  s.boundary.push_back({Vec3(0, 1.2, 0), Vec3(0, -1, 0)});  // a wall 1.2 above the centre: gap 0.2
  return s;
}

TEST(Controller, UIsTheSumOfTheFourTerms) {
  const Command c = computeCommand(agent(), Vec3(0, 0, 0), scene());
  EXPECT_TRUE(c.u.isApprox(c.ug + c.ucr + c.uct + c.uo));
  EXPECT_NE(c.ucr, Vec3::Zero());
  EXPECT_NE(c.uct, Vec3::Zero());
  EXPECT_TRUE(c.uo.isApprox(Vec3(0, -30 * 0.1, 0)));  // 30 * (0.3 - 0.2) away from the wall
}

AgentParams onARoad() {  // bound east by a constant field, as on Case 5's road
  AgentParams a = agent();
  a.purpose.kind = PurposeKind::Constant;
  a.purpose.velocity = Vec3(1, 0, 0);
  return a;
}

TEST(Controller, AnAgentOnARoadLeansToItsRight) {
  const Command c = computeCommand(onARoad(), Vec3::Zero(), Sensing{}, nullptr, 0.1);
  EXPECT_LT(c.uct.y(), 0.0);  // bound east, its right is -y: the side the common circulation passes on
  EXPECT_DOUBLE_EQ(c.uct.x(), 0.0);
  EXPECT_GT(c.u.x(), 0.0);  // and it still goes its way
  AgentParams paper = onARoad();
  paper.safety = false;  // the paper's own controller does not lean
  EXPECT_EQ(computeCommand(paper, Vec3::Zero(), Sensing{}, nullptr, 0.1).uct, Vec3::Zero());
}

TEST(Controller, NoLeanWhileAStillBodyIsInTheRing) {
  Sensing s;
  s.neighbours.push_back({Vec3(-4.0, 0, 0), 1.0});  // behind it, beyond the shell: no CRF of its own
  const Command moving = computeCommand(onARoad(), Vec3::Zero(), s, nullptr, 0.1);
  s.neighbours.front().still = true;
  const Command beside_still = computeCommand(onARoad(), Vec3::Zero(), s, nullptr, 0.1);
  EXPECT_LT(moving.uct.y(), 0.0);
  EXPECT_EQ(beside_still.uct, Vec3::Zero());  // it passes the still body by circulation alone
}

TEST(Controller, ARobotOnARoadLeansLessAndAlways) {
  AgentParams robot = onARoad();
  robot.dynamics.kind = DynamicsKind::DoubleIntegrator;
  const Command disc = computeCommand(onARoad(), Vec3::Zero(), Sensing{}, nullptr, 0.1);
  const Command body = computeCommand(robot, Vec3::Zero(), Sensing{}, nullptr, 0.1);
  EXPECT_LT(body.uct.y(), 0.0);
  EXPECT_LT(-body.uct.y(), -disc.uct.y());
  Sensing s;
  s.neighbours.push_back({Vec3(-4.0, 0, 0), 1.0});
  s.neighbours.front().still = true;
  EXPECT_TRUE(computeCommand(robot, Vec3::Zero(), s, nullptr, 0.1).uct.isApprox(body.uct));
}

TEST(Controller, NeighbourOutsideTheShellExertsNothing) {
  Sensing s;
  s.neighbours.push_back({Vec3(3.6, 0, 0), 1.0});  // gap 1.6 > delta 1.5
  const Command c = computeCommand(agent(), Vec3::Zero(), s);
  EXPECT_EQ(c.ucr, Vec3::Zero());
  EXPECT_EQ(c.uct, Vec3::Zero());
}

TEST(Controller, NonCooperativeAgentIgnoresTheCrf) {  // Case 4's D2
  AgentParams a = agent();
  a.cooperative = false;
  const Command c = computeCommand(a, Vec3::Zero(), scene());
  EXPECT_EQ(c.ucr, Vec3::Zero());
  EXPECT_EQ(c.uct, Vec3::Zero());
  EXPECT_TRUE(c.u.isApprox(c.ug + c.uo));
}

TEST(Controller, CirculationOffKeepsTheRadialPart) {  // Case 6
  AgentParams a = agent();
  const Command on = computeCommand(a, Vec3::Zero(), scene());
  a.circulation = false;
  const Command off = computeCommand(a, Vec3::Zero(), scene());
  EXPECT_EQ(off.uct, Vec3::Zero());
  EXPECT_TRUE(off.ucr.isApprox(on.ucr));
}

TEST(Controller, NoPartOfUPointsIntoADiscItOverlaps) {
  // A body that does not give way (docs/reliability.md): a saturated PRF toward +x and a neighbour behind pushing it on, against a disc 0.3 m deep
  // in front. Without the guard u points into it; with the barrier's guard it does not, and u is still the sum.
  AgentParams a = agent();
  a.safety = false;  // the barrier weight's own guard, without the discrete-time filter (test_safety.cpp)
  a.radius = 0.5;
  a.goal = Vec3(20, 0, 0);
  a.purpose.max_speed = 1.0;
  a.crf.kr = 0.2;
  a.crf.kt = 0.1;
  Sensing s;
  s.neighbours.push_back({Vec3(0.7, 0.1, 0), 0.5});   // in front, overlapping by 1 - 0.707 = 0.29 m
  s.neighbours.push_back({Vec3(-1.2, -0.1, 0), 0.5});  // behind, in the shell: pushes towards +x
  const Command c = computeCommand(a, Vec3::Zero(), s);
  const Vec3 towards = s.neighbours[0].offset.normalized();
  EXPECT_LE(c.u.dot(towards), 1e-9);
  EXPECT_GT(c.u.norm(), 0.1);  // it may still slide past
  EXPECT_TRUE(c.u.isApprox(c.ug + c.ucr + c.uct + c.uo));

  a.weight.contact = ContactWeight::Paper;  // the paper's weight, without the guard: it presses in
  EXPECT_GT(computeCommand(a, Vec3::Zero(), s).u.dot(towards), 0.5);
}

TEST(Controller, SpeedLimitScalesTheSumLast) {
  AgentParams a = agent();
  a.max_speed = 0.5;
  const Command c = computeCommand(a, Vec3::Zero(), scene());
  const Vec3 sum = c.ug + c.ucr + c.uct + c.uo;
  EXPECT_NEAR(c.u.norm(), 0.5, 1e-12);
  EXPECT_NEAR(c.u.normalized().dot(sum.normalized()), 1.0, 1e-12);
}

Eigen::Matrix3d rotationZ(double angle) {
  return Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
}

/// The command for the scene of scene() and agent(), with every position, offset and normal mapped by T.
Command commandInMappedScene(const Eigen::Matrix3d& T, const Vec3& x) {
  AgentParams a = agent();
  a.goal = T * a.goal;
  Sensing s = scene();
  for (auto& n : s.neighbours) n.offset = T * n.offset;
  for (auto& b : s.boundary) {
    b.offset = T * b.offset;
    b.normal = T * b.normal;
  }
  return computeCommand(a, T * x, s);
}

TEST(Controller, RotatingTheSceneRotatesTheAnswer) {
  const Eigen::Matrix3d R = rotationZ(0.7);
  const Vec3 x(0.3, -0.2, 0);
  const Command c = computeCommand(agent(), x, scene());
  const Command cr = commandInMappedScene(R, x);
  EXPECT_TRUE(cr.u.isApprox(R * c.u, 1e-12));
  EXPECT_TRUE(cr.uct.isApprox(R * c.uct, 1e-12));
}

TEST(Controller, MirroringTheSceneMirrorsAllButTheCirculationWhichReverses) {
  // A reflection turns counter-clockwise into clockwise, so uct comes back mirrored and negated:
  // the common circulation sense (figure 10) is a chirality, not a symmetry.
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
  const Vec3 x(0.3, -0.2, 0);
  const Command c = computeCommand(agent(), x, scene());
  const Command cm = commandInMappedScene(M, x);
  EXPECT_TRUE(cm.ug.isApprox(M * c.ug, 1e-12));
  EXPECT_TRUE(cm.ucr.isApprox(M * c.ucr, 1e-12));
  EXPECT_TRUE(cm.uo.isApprox(M * c.uo, 1e-12));
  EXPECT_TRUE(cm.uct.isApprox(-(M * c.uct), 1e-12));
}

TEST(Controller, ThreeDWithAxisZMatchesTwoDOnAPlanarScene) {
  // The 3-D controller with circulation axis +z on the z = 0 plane is the 2-D controller.
  AgentParams a2 = agent();
  AgentParams a3 = agent();
  a3.crf.axis = Vec3(0, 0, 2).normalized();
  const Command c2 = computeCommand(a2, Vec3(0.1, 0.2, 0), scene());
  const Command c3 = computeCommand(a3, Vec3(0.1, 0.2, 0), scene());
  EXPECT_EQ(c2.u, c3.u);
  EXPECT_EQ(c3.u.z(), 0.0);
}

TEST(Controller, ThreeDCirculationFollowsItsAxis) {
  AgentParams a = agent();
  a.goal = Vec3::Zero();
  a.crf.axis = Vec3::UnitX();
  Sensing s;
  s.neighbours.push_back({Vec3(0, 2.5, 0), 1.0});  // d = (0, -2.5, 0); x-axis cross d = (0, 0, -2.5)
  const Command c = computeCommand(a, Vec3::Zero(), s);
  EXPECT_NEAR(c.uct.x(), 0.0, 1e-15);
  EXPECT_NEAR(c.uct.y(), 0.0, 1e-15);
  EXPECT_LT(c.uct.z(), 0.0);
}

}  // namespace
}  // namespace swirl
