// swirl_world SCENARIO --out DIR: the world process. Exit status 0 for a completed run, 2 for bad input,
// 1 for other failures.

#include "world_node.hpp"
#include "wire/node.hpp"

#include "swirl/scenario.hpp"

#include "swirl/cli.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swirl_world: the world process of a distributed swirl run"};
  swirl::WorldOptions o;
  std::string mode = "lockstep", failed = "freeze";
  std::string resume;
  app.add_option("scenario", o.scenario_path, "scenario YAML file (not with --resume)")->check(CLI::ExistingFile);
  app.add_option("--out,-o", o.out_dir, "run directory to write");
  app.add_option("--resume", resume, "continue the run in this directory, left by a killed world, from its last step")
      ->check(CLI::ExistingDirectory);
  app.add_option("--domain,-d", o.domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("SWIRL_DOMAIN");
  app.add_option("--discovery-server", o.discovery_server,
                 "discover through the Fast DDS Discovery Server at IP:PORT[;IP:PORT...] (docs/deployment.md)")
      ->check(swirl::cli::fromCheck(swirl::wire::checkDiscoveryServer, "IP:PORT"));
  app.add_option("--mode", mode, "lockstep (deterministic) or realtime (fixed rate)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--deadline", o.deadline, "lockstep: longest wait for the commands of a step [s]")
      ->check(swirl::cli::positive());
  app.add_option("--start-timeout", o.start_timeout, "wait this long for the scenario's agents [s]")
      ->check(swirl::cli::nonNegative());
  app.add_option("--liveliness", o.liveliness_lease, "the lease [s] of this participant (announced every quarter lease): a dead agent is noticed this long after it dies; agents must use the same value")
      ->check(CLI::Range(0.05, 60.0));
  app.add_option("--rematch-after", o.rematch_after,
                 "an agent silent this long (and two leases) while its participant lives gets a new sensing writer; "
                 "after 3 of those, an agent heard from before has failed [s]")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--failed", failed, "what a failed agent leaves: freeze (a frozen body) or remove")
      ->check(CLI::IsMember({"freeze", "remove"}));
  app.add_option("--time-scale", o.time_scale, "realtime: simulated seconds per wall-clock second")
      ->check(CLI::Range(0.01, 100.0));
  app.add_option("--hold", o.hold, "realtime: a command older than this decays [s]")->check(swirl::cli::nonNegative());
  app.add_option("--decay", o.decay, "realtime: time for a stale command to decay to zero [s]")
      ->check(swirl::cli::positive());
  app.add_option("--max-command-speed", o.max_command_speed, "refuse commands faster than this [m/s]")
      ->check(swirl::cli::positive());
  app.add_flag("--ros2", o.ros2, "also publish /swirl/poses and /swirl/markers for ROS 2 tools (docs/ros2.md)");
  app.add_option("--ros2-rate", o.ros2_rate, "the ROS 2 mirror's largest update rate [Hz]")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--http", o.http_port, "serve the live view on http://127.0.0.1:PORT/ (0: off)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--http-bind", o.http_bind, "the address the live view listens on (0.0.0.0: every interface)");
  app.add_option("--secure", o.secure, "DDS Security with the files of scripts/make-security in this folder")
      ->check(CLI::ExistingDirectory);
  app.add_option("--step-times", o.step_times, "write each step's wall time [s] to this CSV file (benchmarks)");
  app.add_flag("--quiet,-q", o.quiet, "print nothing but errors");
  if (const auto stop = swirl::cli::parse(app, argc, argv)) return *stop;
  if (!resume.empty()) {
    if (!o.scenario_path.empty() || !o.out_dir.empty()) {
      std::cerr << "error: --resume " << resume << ": the scenario and the run directory are the record's; "
                << "give neither a scenario nor --out\n";
      return 2;
    }
    for (const char* file : {"scenario.yaml", "trajectories.csv", "summary.json"})
      if (!std::filesystem::exists(resume + "/" + file)) {
        std::cerr << "error: --resume " << resume << ": not a run directory (no " << file << ")\n";
        return 2;
      }
    o.resume = true;
    o.out_dir = resume;
    o.scenario_path = resume + "/scenario.yaml";
  } else if (o.scenario_path.empty() || o.out_dir.empty()) {
    std::cerr << "error: a scenario file and --out DIR are required (or --resume DIR)\n";
    return 2;
  }
  o.realtime = mode == "realtime";
  o.remove_failed = failed == "remove";

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const int code = swirl::cli::exitStatusOf([&] { return swirl::runWorld(o, g_stop); });
  // Everything is recorded. Leave without tearing the DDS participant down: Fast DDS 2.9.1 (Debian's build keeps
  // its assertions) can abort in PDP::check_remote_participant_liveliness when a graceful participant removal
  // races a lease check, as at the end of a run when every agent leaves at once. The OS closes the sockets; with
  // UDP only, nothing is left behind, and peers notice us through our lease as they would a crash.
  std::fflush(nullptr);
  std::_Exit(code);
}
