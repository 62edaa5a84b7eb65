#include "swirl/sensing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace swirl {
namespace {

TEST(Sensing, GridPairsEqualTheBruteForcePairs) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-30.0, 30.0), rad(0.3, 1.2), range(0.0, 2.0);
  for (int dim : {2, 3}) {
    std::vector<Body> bodies;
    for (int i = 0; i < 400; ++i)
      bodies.push_back({Vec3(pos(rng), pos(rng), dim == 3 ? pos(rng) : 0.0), rad(rng), range(rng)});
    std::vector<std::pair<int, int>> brute;
    for (int i = 0; i < 400; ++i)
      for (int j = i + 1; j < 400; ++j) {
        const double reach = bodies[i].radius + bodies[i].sensing_range + bodies[j].radius + bodies[j].sensing_range;
        if ((bodies[i].position - bodies[j].position).norm() < reach) brute.emplace_back(i, j);
      }
    EXPECT_FALSE(brute.empty());
    EXPECT_EQ(candidatePairs(bodies), brute) << "dimension " << dim;
  }
}

TEST(Sensing, DensePairsEqualTheBruteForcePairsAcrossNegativeCells) {
  // Thousands of pairs (the counting-sort path of sortPairs) in a crowd that straddles the origin.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-12.0, 9.0);
  std::vector<Body> bodies;
  for (int i = 0; i < 1500; ++i) bodies.push_back({Vec3(pos(rng), pos(rng), 0.0), 0.5, 0.8});
  std::vector<std::pair<int, int>> brute;
  for (int i = 0; i < 1500; ++i)
    for (int j = i + 1; j < 1500; ++j)
      if ((bodies[i].position - bodies[j].position).norm() < 2.6) brute.emplace_back(i, j);
  ASSERT_GT(brute.size(), 1000u);
  EXPECT_EQ(candidatePairs(bodies), brute);
}

std::vector<std::pair<int, int>> brutePairs(const std::vector<Body>& bodies) {
  std::vector<std::pair<int, int>> brute;
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      const double reach = bodies[i].radius + bodies[i].sensing_range + bodies[j].radius + bodies[j].sensing_range;
      if ((bodies[i].position - bodies[j].position).norm() < reach) brute.emplace_back(i, j);
    }
  return brute;
}

TEST(Sensing, OnePairFinderGivesTheBruteForcePairsCallAfterCall) {
  // The finder keeps its buffers between calls: a big 3-D crowd, a line of bodies one cell apart along x (a long
  // row of cells), then a small flat crowd must all come out as from scratch.
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> pos(-20.0, 20.0);
  std::vector<Body> crowd, line, small;
  for (int i = 0; i < 2000; ++i) crowd.push_back({Vec3(pos(rng), pos(rng), pos(rng)), 0.5, 0.8});
  for (int i = 0; i < 3000; ++i) line.push_back({Vec3(2.5 * i - 3000.0, 1.0, 0.0), 0.5, 0.8});
  for (int i = 0; i < 30; ++i) small.push_back({Vec3(0.1 * pos(rng), 0.1 * pos(rng), 0.0), 0.5, 0.8});
  PairFinder finder;
  std::vector<std::pair<int, int>> pairs;
  for (const auto* bodies : {&crowd, &line, &small, &crowd}) {
    finder.find(*bodies, pairs);
    const auto brute = brutePairs(*bodies);
    EXPECT_FALSE(brute.empty());
    EXPECT_EQ(pairs, brute) << bodies->size() << " bodies";
  }
}

TEST(Sensing, AWorkspaceTooWideForOneCellNumberStillGivesTheBruteForcePairs) {
  // Tiny bodies 2,000 km apart: 5e8 cells a side, too many for the sort-and-sweep's 64-bit cell number, so the
  // finder falls back to its hash. Two crowds, one at each corner, with pairs in each.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> near(0.0, 0.01);
  std::vector<Body> bodies;
  for (int i = 0; i < 300; ++i) {
    const double side = i % 2 ? 1e6 : -1e6;
    bodies.push_back({Vec3(side + near(rng), side + near(rng), side + near(rng)), 0.001, 0.001});
  }
  PairFinder finder;
  std::vector<std::pair<int, int>> pairs;
  finder.find(bodies, pairs);
  const auto brute = brutePairs(bodies);
  EXPECT_GT(brute.size(), 10u);
  EXPECT_EQ(pairs, brute);
}

TEST(Sensing, SortPairsSortsAndDropsDuplicates) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> index(0, 99);
  std::vector<std::pair<int, int>> pairs;
  for (int k = 0; k < 500; ++k) {
    const int a = index(rng), b = index(rng);
    if (a != b) pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  pairs.insert(pairs.end(), pairs.begin(), pairs.begin() + 50);  // duplicates
  std::vector<std::pair<int, int>> expected = pairs;
  std::sort(expected.begin(), expected.end());
  expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
  sortPairs(pairs, 100);
  EXPECT_EQ(pairs, expected);
}

TEST(Sensing, RingSeesADiscThatTouchesItAndNoFurther) {
  const Body me{Vec3::Zero(), 1.0, 1.5};
  EXPECT_TRUE(inRing(me, {Vec3(3.4, 0, 0), 1.0, 0.0}));   // its disc reaches 2.4 < 2.5
  EXPECT_FALSE(inRing(me, {Vec3(3.6, 0, 0), 1.0, 0.0}));  // 2.6
}

TEST(Sensing, EachAgentSeesOnlyItsOwnRingAndTheObstaclesInIt) {
  const std::vector<Body> bodies = {{Vec3(0, 0, 0), 1.0, 1.5}, {Vec3(3, 0, 0), 1.0, 0.5}, {Vec3(20, 0, 0), 1.0, 1.5}};
  const std::vector<Obstacle> obstacles = {HalfSpace{Vec3(0, 2.2, 0), Vec3(0, -1, 0)}};
  std::vector<Sensing> out;
  ProximityAnswer candidates;
  GridProximity(obstacles.size()).query(bodies, candidates);
  senseFromCandidates(bodies, candidates, obstacles, out);
  ASSERT_EQ(out.size(), 3u);
  ASSERT_EQ(out[0].neighbours.size(), 1u);                      // sees body 1 (gap 1 < 1.5)
  EXPECT_TRUE(out[0].neighbours[0].offset.isApprox(Vec3(3, 0, 0)));
  EXPECT_TRUE(out[1].neighbours.empty());                       // its ring is 0.5 wide; the gap is 1
  EXPECT_TRUE(out[2].neighbours.empty());
  ASSERT_EQ(out[0].boundary.size(), 1u);                        // the wall is 1.2 from its surface
  EXPECT_TRUE(out[0].boundary[0].offset.isApprox(Vec3(0, 2.2, 0)));
  EXPECT_TRUE(out[1].boundary.empty());                          // the wall is 1.2 from it too, beyond 0.5
}

/// An executor that calls the body once per index, last index first: any split must give the same answers.
void backwardsOneByOne(std::size_t n, const IndexRange& body) {
  for (std::size_t k = n; k-- > 0;) body(k, k + 1);
}

TEST(Sensing, SplitWorkGivesTheSameSensingAsOneThread) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-60.0, 60.0), rad(0.3, 1.2), range(0.0, 2.0);
  std::vector<Body> bodies;
  for (int i = 0; i < 6000; ++i)  // every tenth maps what it sees
    bodies.push_back({Vec3(pos(rng), pos(rng), 0.0), rad(rng), range(rng), i % 10 == 0 ? 0.5 : 0.0});
  for (int i = 0; i < 900; ++i) bodies.push_back({Vec3(0.003 * i, 0.0, 0.0), 0.3, 0.5});  // one cell, over a slice
  const std::vector<Obstacle> obstacles = {HalfSpace{Vec3(0, 55, 0), Vec3(0, -1, 0)}};
  ProximityAnswer one, split;
  GridProximity serial(obstacles.size()), sliced(obstacles.size());
  sliced.setParallel(backwardsOneByOne);
  serial.query(bodies, one);
  sliced.query(bodies, split);
  EXPECT_GT(one.pairs.size(), 1000u);
  EXPECT_EQ(split.pairs, one.pairs);
  std::vector<Sensing> a, b(bodies.size() + 3);
  std::vector<int> slot(bodies.size());
  for (std::size_t k = 0; k < slot.size(); ++k) slot[k] = static_cast<int>(k) + 3;  // written by slot, past 3 others
  senseFromCandidates(bodies, one, obstacles, a);
  senseFromCandidates(bodies, one, obstacles, b, 2, backwardsOneByOne, &slot);
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const Sensing &x = a[k], &y = b[slot[k]];
    ASSERT_EQ(x.neighbours.size(), y.neighbours.size()) << k;
    for (std::size_t m = 0; m < x.neighbours.size(); ++m) {
      EXPECT_EQ(x.neighbours[m].offset, y.neighbours[m].offset);
      EXPECT_EQ(x.neighbours[m].radius, y.neighbours[m].radius);
    }
    ASSERT_EQ(x.boundary.size(), y.boundary.size()) << k;
    for (std::size_t m = 0; m < x.boundary.size(); ++m) EXPECT_EQ(x.boundary[m].offset, y.boundary[m].offset);
    EXPECT_EQ(x.surface, y.surface) << k;
  }
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(b[k].neighbours.empty());
}

}  // namespace
}  // namespace swirl
