// The discrete-time safety filter: the exact projection, and the property it exists for: from a state without
// overlap, one Euler step of any dt never makes one, whatever the nominal commands and the neighbourhood.
#include "swirl/controller.hpp"
#include "swirl/safety.hpp"
#include "swirl/world_model.hpp"

#include "crowds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace swirl {
namespace {
using testing::crowd;
using testing::filteredVelocities;
using testing::randomDirection;

/// Dykstra's alternating projections onto the ball and each half-space: converges to the same projection,
/// by a different road.
Vec3 dykstra(const Vec3& nominal, double cap, const std::vector<VelocityBound>& bounds) {
  const std::size_t m = bounds.size() + 1;
  std::vector<Vec3> correction(m, Vec3::Zero());
  Vec3 x = nominal;
  for (int sweep = 0; sweep < 20000; ++sweep) {
    for (std::size_t k = 0; k < m; ++k) {
      const Vec3 y = x + correction[k];
      Vec3 p = y;
      if (k < bounds.size()) {
        const double excess = bounds[k].normal.dot(y) - bounds[k].bound;
        if (excess > 0.0) p = y - excess * bounds[k].normal;
      } else if (y.norm() > cap) {
        p = y * (cap / y.norm());
      }
      correction[k] = y - p;
      x = p;
    }
  }
  return x;
}

TEST(Safety, TheFilterIsTheExactProjection) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int dimension = trial % 2 ? 3 : 2;
    const Vec3 nominal = 4.0 * unit(rng) * randomDirection(rng, dimension);
    const double cap = 0.3 + 3.0 * unit(rng);
    std::vector<VelocityBound> bounds;
    const int count = 1 + static_cast<int>(unit(rng) * 8);
    for (int k = 0; k < count; ++k)
      bounds.push_back({randomDirection(rng, dimension), unit(rng) < 0.3 ? 0.0 : 1.5 * unit(rng)});
    const Vec3 u = nearestFeasibleVelocity(nominal, cap, bounds);
    for (const VelocityBound& b : bounds) EXPECT_LE(b.normal.dot(u), b.bound + 1e-11);
    EXPECT_LE(u.norm(), cap + 1e-11);
    if (dimension == 2) {
      EXPECT_EQ(u.z(), 0.0);
    }
    const Vec3 reference = dykstra(nominal, cap, bounds);
    EXPECT_LT((u - reference).norm(), 1e-5) << "trial " << trial;
  }
}

TEST(Safety, AFeasibleNominalIsLeftAlone) {
  const std::vector<VelocityBound> bounds{{Vec3::UnitX(), 1.0}, {Vec3::UnitY(), 0.5}};
  const Vec3 nominal(0.2, -3.0, 0.0);
  EXPECT_EQ(nearestFeasibleVelocity(nominal, 5.0, bounds), nominal);
}

TEST(Safety, ABodyInContactCannotBeApproached) {
  AgentParams a;
  a.goal = Vec3(10, 0, 0);
  a.crf.kr = a.crf.kt = 0.0;  // nothing pushes back: the PRF alone drives it on
  Sensing s;
  s.neighbours.push_back({Vec3(2.0, 0, 0), 1.0});  // touching: gap 0
  const Command c = computeCommand(a, Vec3::Zero(), s, nullptr, 0.1);
  EXPECT_LE(c.u.x(), 0.0);
  EXPECT_TRUE(c.u.isApprox(c.ug + c.ucr + c.uct + c.uo + c.us, 1e-12));
  EXPECT_NE(c.us, Vec3::Zero());
}

TEST(Safety, OffItIsThePapersController) {
  AgentParams a;
  a.goal = Vec3(10, 0, 0);
  a.safety = false;
  Sensing s;
  s.neighbours.push_back({Vec3(2.5, 0, 0), 1.0});
  const Command c = computeCommand(a, Vec3::Zero(), s, nullptr, 10.0);
  EXPECT_EQ(c.us, Vec3::Zero());
  EXPECT_TRUE(c.u.isApprox(c.ug + c.ucr + c.uct + c.uo));
}

TEST(Safety, AStepNeverOutrunsTheRing) {
  AgentParams a;
  a.goal = Vec3(1000, 0, 0);
  a.purpose.max_speed = 100.0;
  a.sensing_range = 1.5;
  const Command c = computeCommand(a, Vec3::Zero(), Sensing{}, nullptr, 0.25);
  EXPECT_LE(c.u.norm() * 0.25, 0.5 * a.sensing_range);
  EXPECT_GT(c.u.norm() * 0.25, 0.49 * a.sensing_range);
}

/// Every pair's and every obstacle's gap after one step, against the gap before: never below zero, except by
/// rounding for bodies that started exactly in contact.
void expectNoOverlapAfterOneStep(const Scenario& s, bool random_nominal, std::mt19937& rng) {
  WorldModel world(s);
  for (const AgentParams& a : s.agents) ASSERT_GE(world.addAgent(a), 0);
  const std::vector<Vec3> velocity = filteredVelocities(world, s, random_nominal, rng);
  const auto& agents = world.agents();
  std::vector<Vec3> before;
  for (const AgentRecord& a : agents) before.push_back(a.position);
  world.step(velocity, s.run.dt);
  for (std::size_t i = 0; i < agents.size(); ++i) {
    for (std::size_t j = i + 1; j < agents.size(); ++j) {
      const double contact = agents[i].params.radius + agents[j].params.radius;
      const double was = (before[i] - before[j]).norm() - contact;
      const double is = (agents[i].position - agents[j].position).norm() - contact;
      EXPECT_GE(is, was < 1e-9 ? -1e-12 : 0.0) << "agents " << i << " and " << j << ", gap before " << was;
    }
    for (std::size_t o = 0; o < s.obstacles.size(); ++o)
      EXPECT_GE(nearestBoundary(s.obstacles[o], agents[i].position).signed_distance - agents[i].params.radius, 0.0)
          << "agent " << i << " and obstacle " << o;
  }
}

/// 200 random crowds, 2-D and 3-D, 2 to 41 bodies, dt from 0.01 to 3 s.
void sweepCrowds(unsigned seed, bool random_nominal) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    const double dt = std::pow(10.0, -2.0 + 2.5 * std::uniform_real_distribution<double>(0, 1)(rng));
    const Scenario s = crowd(rng, trial % 3 == 2 ? 3 : 2, 2 + trial % 40, dt);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expectNoOverlapAfterOneStep(s, random_nominal, rng);
  }
}

TEST(Safety, NoEulerStepMakesAnOverlapFromRandomNominalCommands) { sweepCrowds(11, true); }

TEST(Safety, NoEulerStepMakesAnOverlapFromTheController) { sweepCrowds(12, false); }

}  // namespace
}  // namespace swirl
