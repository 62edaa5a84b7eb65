// swirl_sim SCENARIO --out DIR: runs a scenario in one process, every controller called directly.
// Exit status: 0 when the run completed (whatever the agents' fates), 2 for bad input, 1 for other failures.

#include "swirl/recorder.hpp"
#include "swirl/scenario.hpp"
#include "swirl/simulator.hpp"

#include "swirl/cli.hpp"
#include "openmp_for.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>

namespace {

/// Passes every step on to the recorder and, on a terminal, keeps one progress line up to date: simulation time
/// and the counts of arrived, active, failed and deadlocked agents. Silent when stderr is not a terminal.
class Progress : public swirl::StepObserver {
 public:
  explicit Progress(swirl::StepObserver& next) : next_(next) {}
  void onStep(const swirl::WorldModel& world, const std::vector<swirl::Command>& commands) override {
    next_.onStep(world, commands);
    const auto now = std::chrono::steady_clock::now();
    if (now < next_line_) return;
    next_line_ = now + std::chrono::milliseconds(250);
    std::map<std::string, int> counts;
    for (const auto& a : world.agents()) ++counts[swirl::toString(a.status)];
    std::fprintf(stderr, "\rswirl_sim: t = %8.2f s of %g  arrived %d  active %d  failed %d  deadlocked %d ",
                 world.time(), world.scenario().run.duration, counts["arrived"], counts["active"], counts["failed"],
                 counts["deadlocked"]);
    shown_ = true;
  }
  void onEvents(const std::vector<swirl::Event>& events) override { next_.onEvents(events); }
  ~Progress() override {
    if (shown_) std::fprintf(stderr, "\n");
  }

 private:
  swirl::StepObserver& next_;
  std::chrono::steady_clock::time_point next_line_ = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  bool shown_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swirl_sim: run a scenario in-process with the swirl controller"};
  std::string scenario_path;
  std::string out_dir;
  std::string integrator;
  bool quiet = false;
  bool no_trajectories = false;
  std::vector<std::string> kills, freezes, adds, leaves;
  long record_every = 0;
  int threads = 1;
  app.add_option("scenario", scenario_path, "scenario YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--out,-o", out_dir, "run directory to write")->required();
  app.add_option("--integrator", integrator, "override run.integrator")->check(CLI::IsMember({"euler", "rk4"}));
  double duration = 0.0;
  app.add_option("--duration", duration, "override run.duration [s]")->check(swirl::cli::positive());
  app.add_flag("--quiet,-q", quiet, "print nothing but errors");
  app.add_option("--kill", kills, "kill agent ID at simulation time T [s]: its body stays frozen (ID@T)");
  app.add_option("--freeze", freezes, "agent ID holds still from T for SECONDS, then carries on (ID@T:SECONDS)");
  app.add_option("--add", adds, "a new agent joins at T: ID:X,Y:GX,GY@T or '{id: 9, start: [..], goal: [..]}@T'");
  app.add_option("--leave", leaves, "agent ID leaves the run at T; its body goes (ID@T)");
  app.add_flag("--no-trajectories", no_trajectories,
               "write no trajectories.csv rows (events and summary stay exact); overrides run.record.trajectories");
  app.add_option("--record-every", record_every, "write trajectories.csv rows every K steps; overrides run.record.every")
      ->check(CLI::Range(1L, 1000000000L));
  app.add_option("--threads,-j", threads,
                 "threads for each step's controllers (default 1); the run is the same to the last bit")
      ->check(CLI::Range(1, 256));
  if (const auto stop = swirl::cli::parse(app, argc, argv)) return *stop;

  return swirl::cli::exitStatusOf([&] {
    swirl::Scenario scenario = swirl::loadScenario(scenario_path);
    if (integrator == "euler") scenario.run.integrator = swirl::Integrator::Euler;
    if (integrator == "rk4") scenario.run.integrator = swirl::Integrator::RK4;
    if (duration > 0.0) scenario.run.duration = duration;
    for (const std::string& w : scenario.warnings) std::cerr << "warning: " << w << "\n";

    std::vector<swirl::ScheduledFault> faults;
    for (const auto& [kind, values] : {std::pair{swirl::FaultKind::Kill, &kills}, {swirl::FaultKind::Freeze, &freezes},
                                       {swirl::FaultKind::Add, &adds}, {swirl::FaultKind::Leave, &leaves}})
      for (const std::string& v : *values) faults.push_back(swirl::parseFault(kind, v, scenario));
    swirl::checkFaults(faults, scenario);
    if (record_every > 0) scenario.run.record.every = record_every;
    if (no_trajectories) scenario.run.record.trajectories = false;
    swirl::RunRecorder recorder(out_dir, false, swirl::hasRobots(scenario));
    recorder.copyScenario(scenario_path);
    recorder.setRecording(scenario.run.record);
    swirl::Simulator sim(scenario);
    sim.schedule(std::move(faults));
    sim.setParallel(swirl::openmpFor(threads));
    if (!quiet && isatty(STDERR_FILENO)) {
      Progress progress(recorder);
      sim.run(&progress);
    } else {
      sim.run(&recorder);
    }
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
