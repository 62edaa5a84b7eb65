#pragma once
// Liveness: which admitted agents have failed. A lost command writer (unmatched when its participant's lease ran
// out) fails the agents of its process; a silent agent whose participant lives gets new sensing writers, then fails
// (docs/reliability.md).

#include "agent_links.hpp"
#include "world_node.hpp"

#include "swirl/world_model.hpp"

#include <string>

namespace swirl {

class Liveness {
 public:
  Liveness(const WorldOptions& options, WorldModel& model, AgentLinks& links,
           wire::SignallingListener& command_listener, wire::SignallingListener& announce_listener,
           wire::RemoteDiscovery& writers, bool robots);

  /// Fails the agents whose command writer was lost, or starts their grace if they have not answered yet.
  void handleLostWriters();
  /// Takes out the agents on the other wire (docs/interface.md, "Robots"); handleLostWriters() calls it.
  void dropWrongWire();
  /// Re-makes the sensing writer of an agent silent too long, and fails it after kMaxRematches (at most every
  /// 100 ms).
  void reviveSilentLinks();
  /// Says, once per writer, why a command or announcement writer cannot match the world's reader.
  void warnIncompatible();

  /// Re-made sensing writers before a silent agent whose participant lives is taken for failed.
  static constexpr int kMaxRematches = 3;

 private:
  double lapseGrace() const;
  AgentLinks::Map::iterator failLost(AgentLinks::Map::iterator it, const std::string& why);

  const WorldOptions& options_;
  WorldModel& model_;
  AgentLinks& links_;
  wire::SignallingListener& command_listener_;
  wire::SignallingListener& announce_listener_;
  wire::RemoteDiscovery& writers_;
  const bool robots_;  ///< a scene with robots: its agents are on the robot wire
  Clock::time_point next_silence_check_ = Clock::now();
  long xcdr2_told_ = 0;  ///< XCDR2 payloads dropped, as last counted
};

}  // namespace swirl
