// What an agent remembers of its neighbours: which hold still, and on which side it passes them.
#include "swirl/stillness.hpp"

#include <gtest/gtest.h>

namespace swirl {
namespace {

Sensing aheadOf(const Vec3& x, const Vec3& body) {
  Sensing s;
  s.neighbours.push_back({body - x, 1.0});
  return s;
}

TEST(Stillness, ABodyThatHoldsStillGetsASideAfterStillAfter) {
  StillnessMemory memory(1.0, 2.0);
  const Vec3 dead(0, 0, 0);
  Vec3 x(3, 0, 0);  // behind it, bound for -x
  for (double t = 0.0; t < 1.9; t += 0.1) {
    Sensing s = aheadOf(x, dead);
    memory.observe(x, t, Vec3(-1, 0, 0), Vec3::UnitZ(), s);
    EXPECT_EQ(s.neighbours[0].sense, 1) << "t = " << t;
  }
  // A wall above (its normal points down, into free space): pass below, against the common sense (+y here).
  Sensing s = aheadOf(x, dead);
  s.boundary.push_back({Vec3(0, 1.2, 0), Vec3(0, -1, 0)});
  memory.observe(x, 2.05, Vec3(-1, 0, 0), Vec3::UnitZ(), s);
  EXPECT_EQ(s.neighbours[0].sense, -1);
  EXPECT_GT((s.neighbours[0].sense * circulate(Vec3::UnitZ(), x - dead)).dot(Vec3(0, -1, 0)), 0.0);
  // The choice is kept while it holds still, even where the wall is no longer seen.
  Sensing later = aheadOf(x, dead);
  memory.observe(x, 2.5, Vec3(-1, 0, 0), Vec3::UnitZ(), later);
  EXPECT_EQ(later.neighbours[0].sense, -1);
}

TEST(Stillness, AMovingNeighbourKeepsTheCommonSense) {
  StillnessMemory memory(1.0, 2.0);
  const Vec3 x(3, 0, 0);
  for (double t = 0.0; t < 5.0; t += 0.1) {
    Sensing s = aheadOf(x, Vec3(0, 0.01 * t, 0));  // creeping at 1 cm/s: not still
    s.boundary.push_back({Vec3(0, 1.2, 0), Vec3(0, -1, 0)});
    memory.observe(x, t, Vec3(-1, 0, 0), Vec3::UnitZ(), s);
    EXPECT_EQ(s.neighbours[0].sense, 1) << "t = " << t;
  }
}

TEST(Stillness, WithNothingToChooseByItKeepsTheCommonSense) {
  StillnessMemory memory(1.0, 1.0);
  const Vec3 x(3, 0, 0);
  Sensing s;
  for (double t = 0.0; t <= 1.5; t += 0.1) {
    s = aheadOf(x, Vec3::Zero());
    memory.observe(x, t, Vec3(-1, 0, 0), Vec3::UnitZ(), s);  // head-on, no wall: both sides equal
  }
  EXPECT_EQ(s.neighbours[0].sense, 1);
}

TEST(Stillness, AGateNarrowerThanTheAgentIsPassedAroundNotThrough) {
  // Two still discs 1.05 m apart (surface to surface), across the way of an agent 1.2 m wide bound for -x: it goes
  // over the upper one and under the lower one, whatever the common sense says.
  StillnessMemory memory(0.6, 1.0);
  const Vec3 x(3, 0, 0), upper(0, 1.0, 0), lower(0, -1.05, 0);
  Sensing s;
  for (double t = 0.0; t <= 1.5; t += 0.1) {
    s = Sensing{};
    s.neighbours.push_back({upper - x, 0.5});
    s.neighbours.push_back({lower - x, 0.5});
    memory.observe(x, t, Vec3(-1, 0, 0), Vec3::UnitZ(), s);
  }
  const auto heading = [&](const NeighbourObservation& n) {
    return (n.sense * circulate(Vec3::UnitZ(), -n.offset)).normalized();
  };
  ASSERT_TRUE(s.neighbours[0].still && s.neighbours[1].still);
  EXPECT_GT(heading(s.neighbours[0]).y(), 0.5);   // up, over the upper disc
  EXPECT_LT(heading(s.neighbours[1]).y(), -0.5);  // down, under the lower one
}

}  // namespace
}  // namespace swirl
