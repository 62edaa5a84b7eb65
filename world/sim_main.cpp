// swirl_sim SCENARIO --out DIR: runs a scenario in one process, every controller called directly.
// Exit status: 0 when the run completed (whatever the agents' fates), 2 for bad input, 1 for other failures.

#include "swirl/recorder.hpp"
#include "swirl/scenario.hpp"
#include "swirl/simulator.hpp"

#include "cli_checks.hpp"

#include <cstdio>
#include <iostream>
#include <map>

int main(int argc, char** argv) {
  CLI::App app{"swirl_sim: run a scenario in-process with the swirl controller"};
  std::string scenario_path;
  std::string out_dir;
  std::string integrator;
  bool quiet = false;
  app.add_option("scenario", scenario_path, "scenario YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--out,-o", out_dir, "run directory to write")->required();
  app.add_option("--integrator", integrator, "override run.integrator")->check(CLI::IsMember({"euler", "rk4"}));
  app.add_flag("--quiet,-q", quiet, "print nothing but errors");
  if (const auto stop = swirl::cli::parse(app, argc, argv)) return *stop;

  return swirl::cli::exitStatusOf([&] {
    swirl::Scenario scenario = swirl::loadScenario(scenario_path);
    if (integrator == "euler") scenario.run.integrator = swirl::Integrator::Euler;
    if (integrator == "rk4") scenario.run.integrator = swirl::Integrator::RK4;
    for (const std::string& w : scenario.warnings) std::cerr << "warning: " << w << "\n";

    swirl::RunRecorder recorder(out_dir);
    recorder.copyScenario(scenario_path);
    swirl::Simulator sim(scenario);
    sim.run(&recorder);
    recorder.writeSummary(sim.world());

    if (!quiet) {
      std::map<std::string, int> counts;
      for (const auto& a : sim.world().agents()) ++counts[swirl::toString(a.status)];
      std::printf("%s: %ld steps, t = %.3f s;", scenario.name.c_str(), sim.world().stepIndex(), sim.world().time());
      for (const auto& [status, n] : counts) std::printf(" %s %d", status.c_str(), n);
      std::printf("; min separation %.4f m, %ld overlaps\nrun directory: %s\n", sim.world().minSeparation(),
                  sim.world().overlaps(), out_dir.c_str());
    }
    return 0;
  });
}
