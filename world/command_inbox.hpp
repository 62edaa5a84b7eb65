#pragma once
// The command inbox: the world reads every agent's CommandSample on swirl/command (RobotCommandSample on
// swirl/robot_command in a scene with robots or shapes), checks that it comes from the admitted process and, for a robot,
// that it keeps the body's limits, and turns the answers into one command per body for the step (lockstep), or
// holds and decays the latest (realtime, single integrators only).

#include "agent_links.hpp"
#include "liveness.hpp"
#include "world_node.hpp"

#include "swirl/recorder.hpp"
#include "swirl/world_model.hpp"

#include <atomic>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace swirl {

/// How long to collect: until every live agent has answered, or only until the deadline.
enum class Collect { UntilAllAnswered, UntilDeadline };

class CommandInbox {
 public:
  /// `robots`: a scene with robots or shapes (the robot wire), stepped by `dt` [s].
  CommandInbox(const WorldOptions& options, const std::atomic<bool>& stop, WorldModel& model, wire::Node& node,
               AgentLinks& links, Liveness& liveness, wire::Wakeup& wakeup, wire::SignallingListener& listener,
               bool robots, double dt);

  /// Collects commands until `deadline`, or sooner (UntilAllAnswered) once every live agent has answered. Sensing
  /// and commands are best-effort, so in lockstep a silent agent gets its sensing again every 20 ms.
  void collectUntil(Clock::time_point deadline, Collect collect);
  /// This step's command for every slot, and whether the step is repeatable (WorldModel::setRepeatable). An agent
  /// without an answer holds still, or, a robot, brakes as hard as its limits allow (brakingCommand()).
  void chooseCommands(std::vector<Command>& out);
  /// The number of command writers matched with the world's reader.
  int matchedWriters() const;
  /// The refused and late commands, as summary counters.
  void countInto(RunRecorder& recorder) const;
  long refusedTotal() const { return refused_total_; }

 private:
  void drainCommands(std::uint64_t step);
  template <class Sample>
  void drainCommandsOf(std::uint64_t step);
  bool everyoneAnswered() const;
  void refuse(int id, const std::string& why);
  void takeCommand(Link& link, const wire::CommandIn& c, std::uint64_t step);

  const WorldOptions& options_;
  const std::atomic<bool>& stop_;
  WorldModel& model_;
  AgentLinks& links_;
  Liveness& liveness_;
  wire::Wakeup& wakeup_;
  const bool robots_;
  const double dt_;  ///< [s]
  wire::dds::TypeSupport command_type_;
  wire::dds::DataReader* reader_ = nullptr;
  std::set<std::pair<int, std::uint64_t>> gone_;  ///< (id, incarnation) of the agents that left
  std::map<std::pair<int, std::string>, long> refusals_;
  long refused_total_ = 0;
  long late_total_ = 0;
};

}  // namespace swirl
