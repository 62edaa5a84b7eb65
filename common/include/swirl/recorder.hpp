#pragma once
// The run directory: trajectories.csv and events.csv, append-only and flushed every step, and summary.json,
// written at the end (and rewritten atomically, so a reader never sees half of it).

#include "swirl/simulator.hpp"

#include <cstdio>
#include <map>
#include <string>

namespace swirl {

class RunRecorder : public StepObserver {
 public:
  /// Creates `directory` if needed and opens its files; throws std::runtime_error naming the path.
  explicit RunRecorder(const std::string& directory);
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
};

}  // namespace swirl
