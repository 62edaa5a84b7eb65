// When an agent gives way: no headway for a while, with a still body close ahead; at most kAttempts times a stop.
#include "swirl/yielding.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swirl {
namespace {

AgentParams bound(int id, const Vec3& goal) {
  AgentParams p;
  p.id = id;
  p.radius = 1.0;
  p.goal = goal;
  return p;
}

Sensing withNeighbour(const Vec3& offset, bool still) {
  Sensing s;
  s.neighbours.push_back({offset, 1.0});
  s.neighbours.back().still = still;
  return s;
}

/// What the safety filter leaves of nominal `ug` in a wedge: nothing.
Command wedged(const Vec3& ug) {
  Command c;
  c.ug = ug;
  c.us = -ug;
  return c;
}

/// One sample, then the wedged command that follows it.
double step(Yielding& y, const Vec3& x, double t, const Vec3& ug, const Sensing& s) {
  const double w = y.observe(x, t, ug, s);
  const Command c = wedged(w * ug);
  y.noteCommand(c, c.u.norm());
  return w;
}

/// The times [s] at which an agent held at `x` starts and stops giving way, sampled every 0.01 s up to `until`.
std::vector<double> switches(Yielding& y, const Vec3& x, const Vec3& ug, const Sensing& s, double until) {
  std::vector<double> at;
  double last = 1.0;
  for (int k = 0; k * 0.01 <= until; ++k) {
    const double w = step(y, x, k * 0.01, ug, s);
    if (w != last) at.push_back(k * 0.01);
    last = w;
    EXPECT_EQ(w, y.weight());
  }
  return at;
}

TEST(Yielding, HeldAgainstAStillBodyItGivesWayAfterTheWaitForItsDrawnTimesThenStops) {
  const AgentParams p = bound(6, Vec3(10, 0, 0));
  Yielding y(p, 10.0);  // waits 4 s
  const std::vector<double> at = switches(y, Vec3::Zero(), Vec3(1, 0, 0), withNeighbour(Vec3(2.1, 0, 0), true), 120.0);
  ASSERT_EQ(at.size(), 2u * Yielding::kAttempts);  // held in place, it never gains ground: then it stops trying
  EXPECT_NEAR(at[0], 4.0, 0.011);
  for (int k = 0; k < Yielding::kAttempts; ++k) {
    EXPECT_NEAR(at[2 * k + 1] - at[2 * k], Yielding::duration(6, k), 0.011) << k;
    if (k > 0) {
      EXPECT_NEAR(at[2 * k] - at[2 * k - 1], 4.0, 0.011) << k;  // a fresh wait after each
    }
  }
  EXPECT_EQ(y.times(), Yielding::kAttempts);
  EXPECT_FALSE(y.mayGiveWay());
}

TEST(Yielding, NewGroundGivesItItsTriesBack) {
  const AgentParams p = bound(3, Vec3(100, 0, 0));
  Yielding y(p, 10.0);
  const Sensing blocked = withNeighbour(Vec3(2.1, 0, 0), true);
  double t = 0.0;
  for (; t < 80.0; t += 0.01) step(y, Vec3::Zero(), t, Vec3(1, 0, 0), blocked);
  ASSERT_EQ(y.times(), Yielding::kAttempts);
  for (double x = 0.0; x < 3.0; x += 0.01, t += 0.01) step(y, Vec3(x, 0, 0), t, Vec3(1, 0, 0), Sensing{});
  EXPECT_FALSE(y.mayGiveWay());
  bool gave_way = false;
  for (double until = t + 10.0; t < until && !gave_way; t += 0.01)
    gave_way = step(y, Vec3(3, 0, 0), t, Vec3(1, 0, 0), blocked) < 0.0;
  EXPECT_TRUE(gave_way);
  EXPECT_EQ(y.times(), Yielding::kAttempts + 1);
}

TEST(Yielding, AMovingNeighbourABodyBehindOrOneFarAheadIsNoReason) {
  const AgentParams p = bound(1, Vec3(10, 0, 0));
  for (const Sensing& s : {withNeighbour(Vec3(2.1, 0, 0), false), withNeighbour(Vec3(-2.1, 0, 0), true),
                           withNeighbour(Vec3(2.6, 0, 0), true), Sensing{}}) {
    Yielding y(p, 10.0);
    EXPECT_TRUE(switches(y, Vec3::Zero(), Vec3(1, 0, 0), s, 20.0).empty());
    EXPECT_EQ(y.times(), 0);
    EXPECT_FALSE(y.mayGiveWay());
  }
}

TEST(Yielding, NearItsGoalOrNonCooperativeItNeverGivesWay) {
  AgentParams p = bound(1, Vec3(10, 0, 0));
  const Sensing blocked = withNeighbour(Vec3(2.1, 0, 0), true);
  Yielding settling(p, 10.0);  // 2.4 m from its goal, within T_i (2.5 m)
  EXPECT_TRUE(switches(settling, Vec3(7.6, 0, 0), Vec3(0.4, 0, 0), blocked, 20.0).empty());
  p.cooperative = false;
  Yielding rogue(p, 10.0);
  EXPECT_TRUE(switches(rogue, Vec3::Zero(), Vec3(1, 0, 0), blocked, 20.0).empty());
}

TEST(Yielding, HeldByTheFieldsNotByTheFilterItStays) {
  // An equilibrium of eq. 18 (Case 6's trap): the CRF's push cancels ug, and the filter takes nothing.
  const AgentParams p = bound(1, Vec3(10, 0, 0));
  Yielding y(p, 10.0);
  const Sensing blocked = withNeighbour(Vec3(2.1, 0, 0), true);
  for (int k = 0; k <= 2000; ++k) {
    Command balanced;
    balanced.ug = Vec3(1, 0, 0);
    balanced.ucr = Vec3(-0.999, 0, 0);
    balanced.u = balanced.ug + balanced.ucr;
    EXPECT_EQ(y.observe(Vec3::Zero(), k * 0.01, Vec3(1, 0, 0), blocked), 1.0);
    y.noteCommand(balanced, balanced.u.norm());
  }
  EXPECT_FALSE(y.mayGiveWay());
}

TEST(Yielding, HeadwayAlongTheFieldStartsTheWaitAgainAndGoingToAndFroDoesNot) {
  const AgentParams p = bound(1, Vec3(10, 0, 0));
  Yielding y(p, 10.0);
  const Sensing s = withNeighbour(Vec3(2.1, 0, 0), true);
  for (int k = 0; k <= 2000; ++k) {  // creeping at 0.02 m/s: 0.08 m per wait, more than the 0.05 m that counts
    const double t = k * 0.01;
    EXPECT_EQ(step(y, Vec3(0.02 * t, 0, 0), t, Vec3(1, 0, 0), s), 1.0) << "t = " << t;
  }
  // Around a corner as the field turns: headway, though the goal comes no closer.
  Yielding cornering(p, 10.0);
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 0.01, a = 0.02 * t;  // on a circle of radius 1 about the goal, at 0.02 m/s
    const Vec3 x = Vec3(10, 0, 0) + Vec3(std::cos(a), std::sin(a), 0), along(-std::sin(a), std::cos(a), 0);
    EXPECT_EQ(step(cornering, x, t, along, s), 1.0) << "t = " << t;
  }
  // Circling in place under a fixed field brings no headway.
  Yielding circling(p, 10.0);
  bool gave_way = false;
  for (int k = 0; k <= 600 && !gave_way; ++k) {
    const double t = k * 0.01;
    gave_way = step(circling, Vec3(0.3 * std::cos(t), 0.3 * std::sin(t), 0), t, Vec3(1, 0, 0), s) < 0.0;
  }
  EXPECT_TRUE(gave_way);
}

TEST(Yielding, AShortDeadlockWindowShortensTheWait) {
  const AgentParams p = bound(2, Vec3(10, 0, 0));
  Yielding y(p, 5.0);  // 0.4 of 5 s
  const std::vector<double> at = switches(y, Vec3::Zero(), Vec3(1, 0, 0), withNeighbour(Vec3(2.1, 0, 0), true), 4.0);
  ASSERT_FALSE(at.empty());
  EXPECT_NEAR(at[0], 2.0, 0.011);
}

TEST(Yielding, TwoAgentsDrawDifferentTimesThatGrowWithEachGiveWay) {
  for (int id = 1; id <= 50; ++id)
    for (int k = 0; k < 6; ++k) {
      const double scale = 1 << std::min(k, 2);
      EXPECT_GE(Yielding::duration(id, k), scale);
      EXPECT_LT(Yielding::duration(id, k), 3.0 * scale);
    }
  int equal = 0;
  for (int id = 1; id < 50; ++id) equal += std::abs(Yielding::duration(id, 0) - Yielding::duration(id + 1, 0)) < 0.05;
  EXPECT_LE(equal, 5);  // of 49 neighbouring pairs, about 2 are expected within 0.05 s of each other
}

}  // namespace
}  // namespace swirl
