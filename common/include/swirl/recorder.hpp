#pragma once
// The run directory: trajectories.csv and events.csv, append-only and flushed every step, and summary.json,
// written at the end (and rewritten atomically, so a reader never sees half of it).

#include "swirl/scenario.hpp"
#include "swirl/simulator.hpp"

#include <cstdio>
#include <map>
#include <string>

namespace swirl {

/// One agent as a run directory left it, for swirl_world --resume.
struct RecordedAgent {
  int id = 0;
  AgentStatus status = AgentStatus::Active;
  Vec3 position = Vec3::Zero();  ///< at the resume step [m]
  double radius = 1.0, sensing_range = 1.0, target_radius = 2.0;  ///< [m]
  Vec3 start = Vec3::Zero(), goal = Vec3::Zero(), finish_direction = Vec3::Zero();
  double arrival_time = 0.0, path_length = 0.0, max_curvature = 0.0;  ///< from summary.json (up to 1 s old)
  bool in_workspace = true;  ///< false: it had left, was rejected or removed before the resume step
};

/// Where a killed run resumes: its last complete step (recorded again by the resumed world) and the agents there.
struct RecordedRun {
  long step = 0;
  double time = 0.0;  ///< [s]
  std::vector<RecordedAgent> agents;
  double min_separation = 0.0, min_obstacle_clearance = 0.0;
  long overlaps = 0, obstacle_overlaps = 0;
};

/// Reads a run directory left by a killed world and cuts trajectories.csv back to just before its last complete
/// step, which the resumed world records again. Throws std::runtime_error naming the file when it cannot.
RecordedRun prepareResume(const std::string& directory);

class RunRecorder : public StepObserver {
 public:
  /// Creates `directory` if needed and opens its files (appends to them when `append`, for --resume); throws
  /// std::runtime_error naming the path. `robot_columns`: trajectories.csv also has each row's heading and model
  /// command (theta, v, omega, ax, ay, az; docs/recording.md), for scenes with robots (dynamics.hpp).
  explicit RunRecorder(const std::string& directory, bool append = false, bool robot_columns = false);
  ~RunRecorder() override;
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  void onStep(const WorldModel& world, const std::vector<Command>& commands_by_slot) override;
  void onEvents(const std::vector<Event>& events) override;

  /// Copies the scenario file into the run directory as scenario.yaml, so the run is self-contained.
  void copyScenario(const std::string& path);

  /// Writes summary.json for the world as it is now; `complete` says whether the run has ended. It is replaced
  /// atomically, so a reader (or a run killed with SIGKILL) never sees half of it.
  void writeSummary(const WorldModel& world, bool complete = true);

  /// What onStep writes from now on: every `record.every`-th step's rows, or none (scenario run.record). The
  /// summary does not depend on it: it comes from the world model, which sees every step.
  void setRecording(const RecordSettings& record) { record_ = record; }

  /// A count that the next summary reports under "counters" (the world's refused and late commands).
  void setCounter(const std::string& name, long value) { counters_[name] = value; }

  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
  std::FILE* trajectories_ = nullptr;
  std::FILE* events_ = nullptr;
  std::map<int, int> replans_;  ///< the latest re-plan count each agent reported
  std::map<std::string, long> counters_;
  std::string line_;            ///< one row of trajectories.csv, reused
  RecordSettings record_;
  bool robot_columns_ = false;
};

}  // namespace swirl
