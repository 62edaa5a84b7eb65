// The in-process simulator: determinism, 2-D against 3-D, and the integrators.
#include "swirl/scenario.hpp"
#include "swirl/simulator.hpp"

#include <gtest/gtest.h>

namespace swirl {
namespace {

std::string swap(int dimension, const std::string& integrator, double dt) {
  const bool three = dimension == 3;
  return std::string("dimension: ") + std::to_string(dimension) + "\n" +
         "workspace: {min: [-10, -10" + (three ? ", -10" : "") + "], max: [10, 10" + (three ? ", 10" : "") + "]}\n" +
         "run: {dt: " + std::to_string(dt) + ", duration: 40, integrator: " + integrator + "}\n" +
         "agent_defaults: {prf: {kind: attractor, kg: 0.4, max_speed: none}}\n"
         "agents:\n"
         "  - {id: 1, start: [-4, 0.1" + (three ? ", 0" : "") + "], goal: [4, 0" + (three ? ", 0" : "") + "]}\n" +
         "  - {id: 2, start: [4, 0" + (three ? ", 0" : "") + "], goal: [-4, 0" + (three ? ", 0" : "") + "]}\n";
}

struct Run {
  std::vector<std::vector<Vec3>> positions;
  const WorldModel* world = nullptr;
};

class Collect : public StepObserver {
 public:
  void onStep(const WorldModel& w, const std::vector<Command>&) override {
    std::vector<Vec3> p;
    for (const auto& a : w.agents()) p.push_back(a.position);
    positions.push_back(p);
  }
  void onEvents(const std::vector<Event>&) override {}
  std::vector<std::vector<Vec3>> positions;
};

std::vector<std::vector<Vec3>> simulate(const std::string& text) {
  Simulator sim(parseScenario(text, "inline"));
  Collect c;
  sim.run(&c);
  for (const auto& a : sim.world().agents()) EXPECT_EQ(a.status, AgentStatus::Arrived);
  EXPECT_GT(sim.world().minSeparation(), 0.0);
  return c.positions;
}

TEST(Simulator, IsDeterministic) {
  EXPECT_EQ(simulate(swap(2, "euler", 0.01)), simulate(swap(2, "euler", 0.01)));
}

TEST(Simulator, ThreeDOnThePlaneReproducesTwoD) {
  const auto p2 = simulate(swap(2, "rk4", 0.01));
  const auto p3 = simulate(swap(3, "rk4", 0.01));
  ASSERT_EQ(p2.size(), p3.size());
  for (std::size_t k = 0; k < p2.size(); ++k)
    for (std::size_t i = 0; i < p2[k].size(); ++i) EXPECT_EQ(p2[k][i], p3[k][i]) << "step " << k;
}

TEST(Simulator, EulerConvergesToRk4AsTheStepShrinks) {
  const auto reference = simulate(swap(2, "rk4", 0.01));
  const auto coarse = simulate(swap(2, "euler", 0.01));
  const auto fine = simulate(swap(2, "euler", 0.001));
  // Compare at t = 5 s (step 500 and 5000).
  const double e_coarse = (coarse[500][0] - reference[500][0]).norm();
  const double e_fine = (fine[5000][0] - reference[500][0]).norm();
  EXPECT_GT(e_coarse, 0.0);
  EXPECT_LT(e_fine, 0.2 * e_coarse);  // first order: ten times finer, about ten times closer
}

}  // namespace
}  // namespace swirl
