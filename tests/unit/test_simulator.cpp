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

namespace swirl {
namespace {

TEST(SimulatorFaults, KillFreezeAddAndLeaveHappenAtTheirTimes) {
  Scenario s;
  s.run.dt = 0.1;
  s.run.duration = 3.0;
  for (int id : {1, 2, 3}) {
    AgentParams a = defaultAgentParams();
    a.id = id;
    a.start = Vec3(-5.0, 3.0 * id - 6.0, 0);
    a.goal = Vec3(8.0, 3.0 * id - 6.0, 0);
    completeAgent(a, GivenKeys{});
    s.agents.push_back(a);
  }
  AgentParams joiner = s.agents[0];
  joiner.id = 4;
  joiner.start = Vec3(-5.0, 6.0, 0);
  joiner.goal = Vec3(8.0, 6.0, 0);
  std::vector<ScheduledFault> faults(4);
  faults[0] = {FaultKind::Kill, 1, 0.5, 0.0, {}, "1@0.5"};
  faults[1] = {FaultKind::Freeze, 2, 1.0, 1.0, {}, "2@1:1"};
  faults[2] = {FaultKind::Add, 4, 0.3, 0.0, joiner, "4@0.3"};
  faults[3] = {FaultKind::Leave, 3, 2.0, 0.0, {}, "3@2"};
  Simulator sim(s);
  sim.schedule(faults);
  std::vector<Vec3> at(5);
  const auto& agents = sim.world().agents();
  while (sim.world().time() < 2.95) {
    sim.applyDueFaults();
    const double t = sim.world().time();
    if (std::abs(t - 1.0) < 1e-9) at[2] = agents[1].position;
    if (std::abs(t - 0.6) < 1e-9) at[1] = agents[0].position;
    sim.step();
    if (t > 1.0 + 1e-9 && t < 1.9) {
      EXPECT_EQ(agents[1].position, at[2]) << "frozen at t = " << t;
    }
  }
  EXPECT_EQ(agents[0].status, AgentStatus::Failed);
  EXPECT_TRUE(agents[0].frozen);
  EXPECT_EQ(agents[0].position, at[1]);  // a killed body never moves again
  EXPECT_NE(agents[1].position, at[2]);  // the frozen one carried on after 1 s
  EXPECT_EQ(agents[2].status, AgentStatus::Left);
  ASSERT_EQ(agents.size(), 4u);
  EXPECT_EQ(agents[3].params.id, 4);
  EXPECT_GT(agents[3].position.x(), -5.0);  // it joined and moves
}

}  // namespace
}  // namespace swirl
