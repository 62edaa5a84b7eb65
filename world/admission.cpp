#include "admission.hpp"

#include "resume.hpp"
#include "wire/type_support.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace swirl {

Admission::Admission(const WorldOptions& options, const Scenario& scenario, WorldModel& model, wire::Node& node,
                     AgentLinks& links, wire::SignallingListener& listener, std::function<void()> record_events)
    : options_(options),
      scenario_(scenario),
      model_(model),
      node_(node),
      links_(links),
      record_events_(std::move(record_events)),
      announce_type_(new wire::Guarded<msg::AnnouncementPubSubType>()) {
  reader_ = node_.reader(node_.topic(wire::kAnnounceTopic, announce_type_),
                         node_.stateReaderQos(wire::Durability::TransientLocal, 1), &listener);
}

void Admission::expectBack(const RecordedAgent& r) {
  expected_.push_back(r.id);
  recorded_[r.id] = r;
}

int Admission::drainAnnouncements() {
  msg::Announcement sample;
  wire::dds::SampleInfo info;
  int taken = 0;
  while (reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    ++taken;
    try {
      wire::Announced a = wire::fromMessage(sample);
      const Key key{a.params.id, a.incarnation};
      if (seen_.count(key)) continue;  // an agent repeats its announcement until it is answered
      const auto partitions = writerPartitions(info.publication_handle);
      if (!partitions) {  // discovery has not told yet: take a repeat
        const auto [since, first] = unreported_.emplace(key, Clock::now());
        if (!first && Clock::now() - since->second > std::chrono::seconds(5) && warned_unreported_.insert(key).second)
          model_.note(a.params.id, EventKind::AnnounceWaiting,
                      "its announcements come from a writer whose partition discovery has not reported for 5 s; "
                      "it is admitted once it does");
        continue;
      }
      seen_.insert(key);
      if (const std::string why = wrongPartition(a.params.id, *partitions); !why.empty()) {
        model_.note(a.params.id, EventKind::AnnounceRejected, why);
        continue;
      }
      a.params.target_radius = a.params.radius + a.params.sensing_range;
      pending_.push_back({a, wire::participantOf(info.publication_handle)});
      announced_.insert(a.params.id);
      if (const auto lease = node_.discovery().leaseOf(info.publication_handle))
        leases_[pending_.back().second] = *lease;
      model_.note(a.params.id, EventKind::Join, "incarnation " + std::to_string(a.incarnation));
    } catch (const wire::InvalidSample& e) {
      model_.note(sample.agent_id(), EventKind::AnnounceRejected, e.what());
    }
  }
  return taken;
}

/// The partitions of this writer's publisher, or nullopt while discovery has not reported them. Plain mode has no
/// partitions and needs none: an empty list. A sample can come in before the report does; the agent repeats its
/// announcement, so the world waits for the report.
std::optional<std::vector<std::string>> Admission::writerPartitions(const wire::dds::InstanceHandle_t& writer) const {
  if (options_.secure.empty()) return std::vector<std::string>{};
  return node_.discovery().partitionsOf(writer);
}

/// In secure mode, why an announcement for `id` from a writer in these partitions is not the agent's own: access
/// control lets only agent k's identity publish in partition agent_k, so an id is taken only from its own
/// partition. Empty when it is (and always in plain mode).
std::string Admission::wrongPartition(int id, const std::vector<std::string>& partitions) const {
  if (options_.secure.empty()) return "";
  const std::string own = "agent_" + std::to_string(id);
  if (std::find(partitions.begin(), partitions.end(), own) != partitions.end()) return "";
  const std::string from = partitions.empty() ? "no partition" : "partition " + partitions.front();
  return "announced as agent " + std::to_string(id) + " from " + from + "; in secure mode an identity speaks only "
         "for its own id (partition " + own + ")";
}

bool Admission::allExpectedAnnounced() const {
  std::set<int> present;
  for (const auto& p : pending_) present.insert(p.first.params.id);
  return std::all_of(expected_.begin(), expected_.end(), [&](int id) { return present.count(id) > 0; });
}

std::size_t Admission::rank(int id) const {
  const auto it = std::find(expected_.begin(), expected_.end(), id);
  return it == expected_.end() ? expected_.size() + static_cast<std::size_t>(id)
                               : static_cast<std::size_t>(it - expected_.begin());
}

void Admission::admitAtStart() {
  std::stable_sort(pending_.begin(), pending_.end(), [&](const auto& a, const auto& b) {
    return rank(a.first.params.id) < rank(b.first.params.id);
  });
  admitPending();
}

/// Its slot, or -1 with `reason`: a resumed agent goes back where the record left it, with its measures.
int Admission::admitOne(const AgentParams& params, std::string& reason) {
  const auto back = recorded_.find(params.id);
  if (back != recorded_.end()) {
    const RecordedAgent& r = back->second;
    const int slot = model_.restoreAgent(params, r.position, r.status, false, r.arrival_time, r.path_length,
                                         r.max_curvature);
    recorded_.erase(back);
    return slot;
  }
  // An announcement does not carry the motion model or the shape: the world moves the body as the scenario says.
  AgentParams body = params;
  const AgentParams motion = worldMotion(scenario_, params.id);
  body.dynamics = motion.dynamics;
  body.max_speed = motion.max_speed;
  body.shape = motion.shape;
  body.radius = boundingRadius(body.shape, body.radius);  // an unlisted agent is the shape agent_defaults gives
  return model_.addAgent(body, &reason, Admissions::Batched);
}

/// Why a participant's lease is too long to be admitted, or empty: the world notices a dead agent when its
/// participant's lease runs out, so an agent's lease must not exceed the world's --liveliness (a lease discovery
/// has not reported is taken).
std::string Admission::leaseTooLong(const std::string& participant) const {
  const auto it = leases_.find(participant);
  if (it == leases_.end() || it->second <= options_.liveliness_lease * (1.0 + 1e-6)) return "";
  return "its participant's lease is " + secondsText(it->second) + ", longer than the world's --liveliness " +
         secondsText(options_.liveliness_lease) + ": its death would be noticed only after " + secondsText(it->second) +
         "; give its participant a lease of at most " + secondsText(options_.liveliness_lease);
}

std::string Admission::refusal(const AgentParams& params, const std::string& participant) const {
  if (std::string reason = leaseTooLong(participant); !reason.empty()) return reason;
  if (node_.discovery().wroteOnWatchedTopic(participant)) return onTheOtherWire(onRobotWire(scenario_));
  if (recorded_.count(params.id)) return "";  // a resumed agent goes back with its recorded entry
  return differsFromScenario(params);
}

void Admission::send(const std::vector<Reply>& replies) {
  if (replies.empty()) return;
  record_events_();
  for (const auto& [id, incarnation, state, reason] : replies) {
    if (state == msg::REJECTED && !options_.quiet) std::printf("swirl_world: agent %d rejected: %s\n", id, reason.c_str());
    links_.reply(id, incarnation, state, reason);
  }
}

void Admission::refuseEarly() {
  std::vector<Reply> replies;
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const auto& entry) {
                                  const auto& [a, participant] = entry;
                                  const std::string reason = refusal(a.params, participant);
                                  if (reason.empty()) return false;
                                  model_.note(a.params.id, EventKind::Reject, reason);
                                  replies.push_back({a.params.id, a.incarnation, msg::REJECTED, reason});
                                  return true;
                                }),
                 pending_.end());
  for (const auto& [id, incarnation, state, reason] : replies)
    if (std::none_of(pending_.begin(), pending_.end(), [&](const auto& p) { return p.first.params.id == id; }))
      announced_.erase(id);  // until a right one comes, it is absent
  send(replies);
}

void Admission::admitPending() {
  refuseEarly();  // discovery may have told more since the announcement came (the other wire)
  std::vector<Reply> replies;
  for (auto& [a, participant] : pending_) {
    std::string reason;
    const int slot = admitOne(a.params, reason);
    if (slot < 0) {
      replies.push_back({a.params.id, a.incarnation, msg::REJECTED, reason});
      continue;
    }
    links_.add(a.params.id, slot, a.incarnation, participant);
    replies.push_back({a.params.id, a.incarnation, msg::ADMITTED, onRobotWire(scenario_) ? wire::kRobotWireAdmission : ""});
  }
  if (!pending_.empty()) model_.updateAdmissions();
  pending_.clear();
  send(replies);
}

void Admission::noteAbsent(double waited) {
  for (int id : expected_)
    if (!announced_.count(id) && !recorded_.count(id))
      model_.note(id, EventKind::Absent,
                  "listed in the scenario, but no announcement of it that could be admitted came within " +
                      secondsText(waited) + " (--start-timeout); the run goes on without it, and admits it if it "
                      "comes later");
}

void Admission::failThoseNotBack() {
  for (const auto& [id, r] : recorded_) {
    const int slot = model_.restoreAgent(recordedParams(scenario_, r), r.position, r.status, false, r.arrival_time,
                                         r.path_length, r.max_curvature);
    model_.markFailed(slot, !options_.remove_failed, "did not come back after the world restarted");
  }
  recorded_.clear();
}

/// The world owns the scenario: an agent it lists must announce its entry (radius, delta, sensing range, start,
/// goal, cooperation), or a lockstep run would not be the scenario's. Returns why not, or empty. Agents the
/// scenario does not list bring their own values.
std::string Admission::differsFromScenario(const AgentParams& announced) const {
  const auto listed = std::find_if(scenario_.agents.begin(), scenario_.agents.end(),
                                   [&](const AgentParams& p) { return p.id == announced.id; });
  if (listed == scenario_.agents.end()) return "";
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
  const auto show = [](const Vec3& v) {
    return "(" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) + ")";
  };
  const std::string prefix = "announced ";
  const std::string suffix = " for agent " + std::to_string(announced.id) + "; a listed agent announces its entry";
  const std::pair<const char*, std::pair<double, double>> numbers[] = {
      {"radius", {announced.radius, listed->radius}},
      {"delta", {announced.weight.delta, listed->weight.delta}},
      {"sensing_range", {announced.sensing_range, listed->sensing_range}}};
  for (const auto& [name, values] : numbers)
    if (!near(values.first, values.second))
      return prefix + name + " " + std::to_string(values.first) + " m, but the scenario gives " +
             std::to_string(values.second) + " m" + suffix;
  for (const auto& [name, a, b] : {std::tuple{"start", announced.start, listed->start},
                                   std::tuple{"goal", announced.goal, listed->goal}})
    if (!near(a.x(), b.x()) || !near(a.y(), b.y()) || !near(a.z(), b.z()))
      return prefix + name + " " + show(a) + ", but the scenario gives " + show(b) + suffix;
  if (announced.cooperative != listed->cooperative)
    return prefix + (announced.cooperative ? "cooperative" : "non-cooperative") + ", but the scenario says " +
           (listed->cooperative ? "cooperative" : "non-cooperative") + suffix;
  return "";
}

}  // namespace swirl
