#include "liveness.hpp"

#include "wire/type_support.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace swirl {
namespace {
constexpr const char* kLeaseBeforeAnswer = "its participant's lease ran out before its first answer";
}  // namespace

Liveness::Liveness(const WorldOptions& options, WorldModel& model, AgentLinks& links,
                   wire::SignallingListener& command_listener, wire::SignallingListener& announce_listener,
                   wire::RemoteDiscovery& writers, bool robots)
    : options_(options),
      model_(model),
      links_(links),
      command_listener_(command_listener),
      announce_listener_(announce_listener),
      writers_(writers),
      robots_(robots) {
  writers_.watchWritersOn(wire::commandTopic(!robots));
}

/// A lost writer fails every agent of its process (one, or all those of an agent host, swirl_agent --ids), but a
/// loss before an agent's first answer only starts a grace: a process starved past its lease in a start-up storm
/// runs on and is discovered again. Until its first answer the world cannot tell such an agent from a dead one.
void Liveness::handleLostWriters() {
  dropWrongWire();
  // A gone participant is a lost writer too: an agent whose command writer never matched (on the other wire, or
  // dead before discovery completed) has no writer to lose.
  std::vector<std::pair<std::string, Clock::time_point>> lost;
  for (const auto& writer : command_listener_.takeLostWriters()) lost.emplace_back(wire::participantOf(writer.handle), writer.at);
  for (std::string& participant : writers_.takeDroppedParticipants()) lost.emplace_back(std::move(participant), Clock::now());
  for (const auto& [participant, at] : lost) {
    for (auto it = links_.all().begin(); it != links_.all().end();) {
      Link& link = it->second;
      if (link.participant != participant) {
        ++it;
      } else if (!model_.agents()[link.slot].moving()) {
        it = links_.drop(it);  // arrived or failed already: only its writers go
      } else if (link.heard) {
        it = failLost(it, "its process is gone (its participant's " + secondsText(options_.liveliness_lease) +
                              " lease ran out, or its command writer was deleted)");
      } else {
        if (!link.lapsed_at) {
          link.lapsed_at = at;
          model_.note(it->first, EventKind::Lapse,
                      std::string(kLeaseBeforeAnswer) + ": it has " + secondsText(lapseGrace()) +
                          " to answer before it is taken for failed");
        }
        ++it;
      }
    }
  }
}

/// An agent of a process that writes the other wire's command topic can never answer: it is refused at admission
/// (Admission) or, when that writer is discovered after it, it leaves the run at once instead of holding up every
/// step.
void Liveness::dropWrongWire() {
  if (!writers_.anyOnWatchedTopic()) return;  // the usual case: one check per call, not one per agent
  for (auto it = links_.all().begin(); it != links_.all().end();) {
    if (!writers_.wroteOnWatchedTopic(it->second.participant)) {
      ++it;
      continue;
    }
    model_.markLeft(it->second.slot, onTheOtherWire(robots_));
    it = links_.drop(it);
  }
}

/// As long as the first step waits for a first answer.
double Liveness::lapseGrace() const { return std::max(options_.deadline, options_.start_timeout); }

AgentLinks::Map::iterator Liveness::failLost(AgentLinks::Map::iterator it, const std::string& why) {
  model_.markFailed(it->second.slot, !options_.remove_failed, why);
  return links_.drop(it);
}

/// The rule for a one-sided match, where discovery says matched but no data flows (seen with many processes
/// starting at once): an agent whose participant lives (its lease holds) but whose answer the world has awaited
/// for `silence` gets a new sensing writer. That is a new endpoint, so discovery runs again both ways, and the
/// agent, seeing a second writer on its sensing topic, also re-makes its command writer (agent/main.cpp).
/// - An agent heard before (its discovery was complete) that is silent for three rounds has failed: a hung agent
///   is noticed, not waited for at every step.
/// - An agent never heard may still be discovering, which takes seconds on a lossy network: its rounds back off
///   (silence, 2 x, 4 x), and after three it is left to the start timeout and the deadline, never failed here.
/// It also fails an agent whose lease lapsed before its first answer once its grace is over (handleLostWriters).
void Liveness::reviveSilentLinks() {
  const Clock::time_point now = Clock::now();
  if (now < next_silence_check_) return;
  // Time the world itself was not listening (stopped, or busy before the first step) is nobody's silence.
  if (const auto gap = now - next_silence_check_; gap > std::chrono::milliseconds(500))
    for (auto& entry : links_.all())
      if (entry.second.awaited_since) entry.second.awaited_since = std::min(now, *entry.second.awaited_since + gap);
  next_silence_check_ = now + std::chrono::milliseconds(100);
  // Only past its lease is a participant known to live: a killed agent is silent too, until its lease ends (and
  // the lease check may be late), so the silence must also last two leases.
  const double silence = std::max(options_.rematch_after, 2.0 * options_.liveliness_lease);
  for (auto it = links_.all().begin(); it != links_.all().end();) {
    Link& link = it->second;
    const int id = it->first;
    const bool moving = model_.agents()[link.slot].moving();
    if (link.lapsed_at && moving && now - *link.lapsed_at > std::chrono::duration<double>(lapseGrace())) {
      it = failLost(it, std::string(kLeaseBeforeAnswer) + ", and no answer within " + secondsText(lapseGrace()));
      continue;
    }
    const double waited = link.awaited_since ? std::chrono::duration<double>(now - *link.awaited_since).count() : 0;
    const double round = link.heard ? silence : silence * (1 << link.rematches);
    if (moving && waited > round) {
      if (link.rematches < kMaxRematches) {
        ++link.rematches;
        link.awaited_since = now;
        links_.remakeSensingWriter(id);
        model_.note(id, EventKind::Rematch,
                    "no command for " + secondsText(waited) + " while its participant lives" +
                        (link.heard ? "" : ", never heard yet") + ": sensing writer re-made (" +
                        std::to_string(link.rematches) + " of " + std::to_string(kMaxRematches) + ")");
      } else if (link.heard) {
        model_.markFailed(link.slot, !options_.remove_failed,
                          "silent for " + secondsText(waited) + " after " + std::to_string(kMaxRematches) +
                              " re-made sensing writers (its participant lives)");
        it = links_.drop(it);
        continue;
      }
    }
    ++it;
  }
}

/// A command or announcement writer that cannot match (a data representation other than XCDR1) would look like an
/// agent that never answers or never comes: say why, once per writer.
void Liveness::warnIncompatible() {
  for (auto [listener, what] : {std::pair{&command_listener_, "command"}, {&announce_listener_, "announcement"}}) {
    const auto [count, policy] = listener->takeIncompatible();
    if (count <= 0) continue;
    std::string reason = "incompatible QoS policy " + std::to_string(policy);
    if (policy == wire::dds::DATAREPRESENTATION_QOS_POLICY_ID)
      reason = "their data representation is not XCDR1; swirl's types are read as XCDR1 (XCDR_DATA_REPRESENTATION) "
               "only";
    const std::string why = std::to_string(count) + " " + what + " writer(s) cannot match the world's reader: " + reason;
    std::fprintf(stderr, "swirl_world: warning: %s\n", why.c_str());
    model_.note(-1, EventKind::IncompatibleQos, why);
  }
  // A writer that offers another data representation than XCDR1 (XCDR2, say) does not match, or its samples do not
  // decode (wire::Guarded drops them): said once per writer, as discovery reports it, and for every dropped sample.
  for (const std::string& topic : writers_.takeNotXcdr1()) {
    const std::string why = "a writer on " + topic + " offers no XCDR1: swirl's types are read as XCDR1 " +
                            "(XCDR_DATA_REPRESENTATION) only, so nothing it writes is read";
    std::fprintf(stderr, "swirl_world: warning: %s\n", why.c_str());
    model_.note(-1, EventKind::IncompatibleQos, why);
  }
  const long xcdr2 = wire::droppedPayloads().xcdr2.load();
  if (xcdr2 > xcdr2_told_) {
    const std::string why = std::to_string(xcdr2 - xcdr2_told_) + " sample(s) encoded as XCDR2 were dropped: " +
                            "swirl's types are read as XCDR1 (XCDR_DATA_REPRESENTATION) only";
    if (xcdr2_told_ == 0) {
      std::fprintf(stderr, "swirl_world: warning: %s\n", why.c_str());
      model_.note(-1, EventKind::IncompatibleQos, why);
    }
    xcdr2_told_ = xcdr2;
  }
}

}  // namespace swirl
