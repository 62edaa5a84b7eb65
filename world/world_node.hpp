#pragma once
// The world process: it owns the ground truth, senses for each agent with FCL, and talks to each agent process
// over Fast DDS only through that agent's own topics (docs/interface.md).

#include <atomic>
#include <string>

namespace swirl {

struct WorldOptions {
  std::string scenario_path;
  std::string out_dir;
  bool resume = false;           ///< continue the killed run recorded in out_dir (its scenario.yaml) from its last step
  int domain = 0;
  std::string discovery_server;  ///< the Fast DDS Discovery Server(s), IP:PORT[;...]; empty: simple discovery
  bool realtime = false;         ///< false: lockstep
  double deadline = 1.0;         ///< lockstep: longest wait for every live agent's command [s, wall]
  double start_timeout = 30.0;   ///< wait this long for the scenario's agents before starting without them [s]
  double liveliness_lease = 1.0; ///< an agent whose command writer is silent this long has failed [s]
  /// An admitted agent whose participant lives but whose commands stop this long (and two leases) gets its
  /// sensing writer re-made (the rule for a one-sided match, docs/reliability.md); an agent heard from before has
  /// failed after 3 of those [s, wall].
  double rematch_after = 2.0;
  bool remove_failed = false;    ///< false: a failed agent stays as a frozen body
  double time_scale = 1.0;       ///< realtime: simulated seconds per wall-clock second
  double hold = 0.1;             ///< realtime: a command older than this starts to decay [s]
  double decay = 0.2;            ///< realtime: and reaches zero this much later [s]
  double max_command_speed = 100.0;  ///< commands faster than this are refused as absurd [m/s]
  bool ros2 = false;             ///< also publish /swirl/poses and /swirl/markers for ROS 2 tools (docs/ros2.md)
  double ros2_rate = 20.0;       ///< at most this many mirror updates per wall-clock second [Hz]
  int http_port = 0;             ///< > 0: serve the live view on http://http_bind:http_port/
  std::string http_bind = "127.0.0.1";
  std::string secure;            ///< DDS Security: the folder of scripts/make-security (docs/security.md); empty: off
  std::string step_times;       ///< if set, each step's wall time is appended here as "step,seconds"
  bool quiet = false;
};

/// Runs the world until every agent is settled, run.duration passes, or `stop` becomes true.
/// Returns the exit status: 0 for a completed run. Throws ScenarioError for a bad scenario.
int runWorld(const WorldOptions& options, const std::atomic<bool>& stop);

}  // namespace swirl
