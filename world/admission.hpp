#pragma once
// Admission: the world reads the agents' announcements (swirl/announce), checks each against the scenario and, in
// secure mode, against the identity that wrote it, and admits or refuses it on the agent's own admission topic.

#include "agent_links.hpp"
#include "world_node.hpp"

#include "swirl/recorder.hpp"
#include "swirl/scenario.hpp"
#include "swirl/world_model.hpp"

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace swirl {

class Admission {
 public:
  /// `record_events` writes the model's new events to the record: a refusal is recorded before it is sent, since
  /// a refused agent exits at once.
  Admission(const WorldOptions& options, const Scenario& scenario, WorldModel& model, wire::Node& node,
            AgentLinks& links, wire::SignallingListener& listener, std::function<void()> record_events);

  /// An agent the run waits for at its start.
  void expect(int id) { expected_.push_back(id); }
  /// A resumed run's agent: it is expected back, and put back where the record left it when it comes.
  void expectBack(const RecordedAgent& r);
  const std::vector<int>& expected() const { return expected_; }

  /// Takes the new announcements; returns how many were taken (each is noted as a join or a refusal).
  int drainAnnouncements();
  /// Whether every expected agent has announced itself, and whether anyone has, since the last admission; an
  /// announcement refused at once (refuseEarly) does not count.
  bool allExpectedAnnounced() const;
  bool anyAnnounced() const { return !pending_.empty(); }
  bool awaitsResumedAgents() const { return !recorded_.empty(); }

  /// Admits the announced agents in the scenario's order, then the others by id: the slots of the in-process run.
  void admitAtStart();
  /// Admits the agents announced since (in the order they came).
  void admitPending();
  /// Refuses the announced agents that no admission could take (their entry differs from the scenario, their
  /// lease is too long, they are on the other wire). Called while the run waits for its start, so that they learn
  /// why without waiting out --start-timeout, and first thing in admitPending().
  void refuseEarly();
  /// Notes every expected agent that has not announced itself (an absent event each): the run goes on without it.
  void noteAbsent(double waited);
  /// A resumed run's agents that did not come back: failed bodies where the record left them.
  void failThoseNotBack();

 private:
  std::optional<std::vector<std::string>> writerPartitions(const wire::dds::InstanceHandle_t& writer) const;
  std::string wrongPartition(int id, const std::vector<std::string>& partitions) const;
  std::string differsFromScenario(const AgentParams& announced) const;
  std::size_t rank(int id) const;
  std::string leaseTooLong(const std::string& participant) const;
  /// Why an agent announced from `participant` is refused whatever else comes, or empty.
  std::string refusal(const AgentParams& params, const std::string& participant) const;
  int admitOne(const AgentParams& params, std::string& reason);
  /// Sends the replies, after the events are recorded: a refused agent exits at once, and its refusal must be in
  /// events.csv by then.
  using Reply = std::tuple<int, std::uint64_t, msg::AdmissionState, std::string>;  ///< id, incarnation, state, reason
  void send(const std::vector<Reply>& replies);

  const WorldOptions& options_;
  const Scenario& scenario_;
  WorldModel& model_;
  wire::Node& node_;
  AgentLinks& links_;
  std::function<void()> record_events_;
  wire::dds::TypeSupport announce_type_;
  wire::dds::DataReader* reader_ = nullptr;

  using Key = std::pair<int, std::uint64_t>;  ///< (id, incarnation)
  std::vector<int> expected_;
  std::map<int, RecordedAgent> recorded_;  ///< --resume: agents expected back, by id
  std::set<Key> seen_;
  std::set<int> announced_;  ///< the ids whose announcement was taken and not refused at once
  std::map<std::string, double> leases_;  ///< the lease of each announcing participant, as discovery reported it [s]
  /// Secure mode: announcements whose writer's partition is not reported yet, since when; and those warned of.
  std::map<Key, Clock::time_point> unreported_;
  std::set<Key> warned_unreported_;
  std::vector<std::pair<wire::Announced, std::string>> pending_;  ///< announced, with the announcing participant
};

}  // namespace swirl
