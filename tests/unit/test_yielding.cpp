// When an agent gives way: no progress for a while, with a still body close ahead.
#include "swirl/yielding.hpp"

#include <gtest/gtest.h>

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

/// The times [s] at which an agent held at `x` starts and stops giving way, sampled every 0.01 s up to `until`.
std::vector<double> switches(Yielding& y, const Vec3& x, const Vec3& ug, const Sensing& s, double until) {
  std::vector<double> at;
  double last = 1.0;
  for (int k = 0; k * 0.01 <= until; ++k) {
    const double w = y.observe(x, k * 0.01, ug, s);
    if (w != last) at.push_back(k * 0.01);
    last = w;
    EXPECT_EQ(w, y.weight());
  }
  return at;
}

TEST(Yielding, HeldAgainstAStillBodyItGivesWayAfterTheWaitForItsDrawnTime) {
  const AgentParams p = bound(6, Vec3(10, 0, 0));
  Yielding y(p, 4.0);
  const std::vector<double> at = switches(y, Vec3::Zero(), Vec3(1, 0, 0), withNeighbour(Vec3(2.1, 0, 0), true), 12.0);
  ASSERT_GE(at.size(), 2u);
  EXPECT_NEAR(at[0], 4.0, 0.011);
  EXPECT_NEAR(at[1] - at[0], Yielding::duration(6, 0), 0.011);
  EXPECT_EQ(y.times(), at.size() / 2 + at.size() % 2);
  if (at.size() >= 3) EXPECT_NEAR(at[2] - at[1], 4.0, 0.011);  // held again: a fresh wait
}

TEST(Yielding, AMovingNeighbourABodyBehindOrOneFarAheadIsNoReason) {
  const AgentParams p = bound(1, Vec3(10, 0, 0));
  for (const Sensing& s : {withNeighbour(Vec3(2.1, 0, 0), false), withNeighbour(Vec3(-2.1, 0, 0), true),
                           withNeighbour(Vec3(2.6, 0, 0), true), Sensing{}}) {
    Yielding y(p, 4.0);
    EXPECT_TRUE(switches(y, Vec3::Zero(), Vec3(1, 0, 0), s, 20.0).empty());
    EXPECT_EQ(y.times(), 0);
  }
}

TEST(Yielding, ProgressTowardTheGoalStartsTheWaitAgain) {
  const AgentParams p = bound(1, Vec3(10, 0, 0));
  Yielding y(p, 4.0);
  const Sensing s = withNeighbour(Vec3(2.1, 0, 0), true);
  for (int k = 0; k <= 2000; ++k) {  // creeping at 0.02 m/s: 0.08 m per wait, more than the 0.05 m that counts
    const double t = k * 0.01;
    EXPECT_EQ(y.observe(Vec3(0.02 * t, 0, 0), t, Vec3(1, 0, 0), s), 1.0) << "t = " << t;
  }
  // Circling in place (a cycle that brings it no closer) is no progress.
  Yielding circling(p, 4.0);
  bool gave_way = false;
  for (int k = 0; k <= 600 && !gave_way; ++k) {
    const double t = k * 0.01;
    gave_way = circling.observe(Vec3(0.3 * std::cos(t), 0.3 * std::sin(t), 0), t, Vec3(1, 0, 0), s) < 0.0;
  }
  EXPECT_TRUE(gave_way);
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
