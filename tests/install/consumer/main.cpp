// Loads a scenario, evaluates one agent's controller, runs the scene in-process and prints the fates.
#include <swirl/controller.hpp>
#include <swirl/scenario.hpp>
#include <swirl/simulator.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const swirl::Scenario s = swirl::loadScenario(argv[1]);
  const swirl::AgentParams& a = s.agents.front();
  const swirl::Command c = swirl::computeCommand(a, a.start, swirl::Sensing{});
  std::printf("u at the start: %.6f %.6f %.6f\n", c.u.x(), c.u.y(), c.u.z());
  swirl::Simulator sim(s);
  sim.run(nullptr);
  int arrived = 0;
  for (const auto& agent : sim.world().agents()) arrived += agent.status == swirl::AgentStatus::Arrived;
  std::printf("arrived %d of %zu at t = %.3f s\n", arrived, sim.world().agents().size(), sim.world().time());
  return arrived == static_cast<int>(sim.world().agents().size()) ? 0 : 1;
}
