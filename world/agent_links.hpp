#pragma once
// The admitted agents and their private topics (docs/interface.md): the world writes agent k's admission on
// swirl/admission/k and its sensing on swirl/sensing/k (swirl/robot_sensing/k in a scene with robots or shapes), and reads
// every agent's commands on one topic.

#include "steady_clock.hpp"
#include "wire/adapter.hpp"
#include "wire/node.hpp"

#include "swirl/controller.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>

namespace swirl {

/// Why an agent whose process writes the other wire's command topic (it was started with another scenario, or
/// none) can never answer in a scene with (`robots`) or without robots (docs/interface.md, "Robots").
std::string onTheOtherWire(bool robots);

/// One admitted agent process, as the world knows it.
struct Link {
  int slot = -1;  ///< its index in the world model
  std::uint64_t incarnation = 0;
  std::string participant;  ///< the GUID prefix of its participant: commands must come from it
  wire::dds::DataWriter* sensing_writer = nullptr;
  std::optional<Command> step_command;  ///< lockstep: its command for the step in progress
  Command latest;                       ///< realtime: the latest command and when it came
  Clock::time_point latest_at;
  bool has_latest = false;
  /// Since when the world has waited for its command: set by a sensing sample it has not answered, cleared by
  /// its command. (An agent that answered and waits for the others is not silent.)
  std::optional<Clock::time_point> awaited_since;
  int rematches = 0;   ///< re-made sensing writers since it was last heard
  bool heard = false;  ///< it has answered at least once: its discovery was complete then
  /// When its liveliness lapsed before its first answer (a process starved in a start-up storm): it has a grace
  /// to answer before it is taken for failed (Liveness).
  std::optional<Clock::time_point> lapsed_at;
};

/// The links by agent id, with the per-agent writers. Writers are made on first use, or ahead for the agents a
/// scenario expects, so that their discovery overlaps the agents' start-up.
class AgentLinks {
 public:
  using Map = std::map<int, Link>;

  /// `robots`: a scene with robots or shapes, whose sensing goes as RobotSensingSample on swirl/robot_sensing/<id>.
  AgentLinks(wire::Node& node, bool robots);

  /// Makes agent `id`'s admission and sensing writers now, before it comes.
  void prepareWriters(int id);
  /// Links agent `id` and returns its link, with its sensing writer.
  Link& add(int id, int slot, std::uint64_t incarnation, const std::string& participant);
  /// Forgets an agent that failed or left: its two writers and topics go (a process that comes back with the same
  /// id announces again and gets new ones). Returns the next link.
  Map::iterator drop(Map::iterator it);
  /// A new sensing writer for agent `id`: a new endpoint, so discovery runs again both ways.
  void remakeSensingWriter(int id);

  /// Writes agent `id`'s admission sample (transient-local: a late reader still gets it).
  void reply(int id, std::uint64_t incarnation, msg::AdmissionState state, const std::string& reason);
  /// Waits up to `seconds` for every admission writer's samples to be acknowledged.
  void awaitReplies(double seconds);

  /// Sends agent `id` its sensing for this step, and keeps it for re-sends.
  /// A SensingSample, or a RobotSensingSample on the robot wire.
  template <class Sample>
  void sendSensing(int id, Sample sample) {
    Sent& kept = sent_[id] = std::move(sample);
    std::visit([&](auto& m) { links_.at(id).sensing_writer->write(&m); }, kept);
  }
  void resendSensing(int id);

  Map& all() { return links_; }
  const Map& all() const { return links_; }

 private:
  wire::dds::DataWriter* admissionWriter(int id);
  wire::dds::DataWriter* sensingWriter(int id);
  std::string sensingTopic(int id) const;

  wire::Node& node_;
  bool robots_;
  wire::dds::TypeSupport admission_type_, sensing_type_;
  std::map<int, wire::dds::DataWriter*> admission_writers_;
  std::map<int, wire::dds::DataWriter*> sensing_writers_;
  using Sent = std::variant<msg::SensingSample, msg::RobotSensingSample>;
  std::map<int, Sent> sent_;  ///< this step's sensing, by id, for re-sends
  Map links_;
};

}  // namespace swirl
