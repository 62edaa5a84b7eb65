#include "world_node.hpp"

#include "live_view.hpp"
#include "swirl/proximity.hpp"
#include "wire/adapter.hpp"
#include "wire/node.hpp"
#include "wire/type_support.hpp"

#include "swirl/recorder.hpp"
#include "swirl/world_model.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <deque>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <tuple>

#include <unistd.h>

namespace swirl {
namespace {

using Clock = std::chrono::steady_clock;
using wire::dds::DataReader;
using wire::dds::DataWriter;
using wire::dds::SampleInfo;

Clock::time_point after(double seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

/// One admitted agent process and its two private topics.
struct Link {
  int slot = -1;
  std::uint64_t incarnation = 0;
  std::string participant;
  DataWriter* sensing = nullptr;
  std::optional<Command> answer;     ///< the command for the step in progress (lockstep)
  Command latest;                    ///< realtime: the latest command and when it came
  Clock::time_point latest_at;
  bool has_latest = false;
  /// Since when the world has waited for its answer: set by a sensing sample it has not answered, cleared by
  /// its command. (An agent that answered and waits for the others is not silent.)
  std::optional<Clock::time_point> awaited_since;
  int rematches = 0;   ///< re-made sensing writers since it was last heard
  bool heard = false;  ///< it has answered at least once: its discovery was complete then
  /// When its liveliness lapsed before its first answer (a process starved in a start-up storm): it has
  /// lapseGrace() to answer before it is taken for failed.
  std::optional<Clock::time_point> lapsed_at;
};

/// Re-made sensing writers before a silent agent whose participant lives is taken for failed.
constexpr int kMaxRematches = 3;

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g s", s);
  return text;
}

wire::NodeOptions nodeOptions(const WorldOptions& o) {
  wire::NodeOptions n;
  n.domain = o.domain;
  n.name = "swirl_world";
  n.liveliness_lease = o.liveliness_lease;
  n.discovery_server = o.discovery_server;
  if (!o.secure.empty()) {  // agents write in their own partitions agent_<id> (docs/security.md)
    n.security_dir = o.secure;
    n.identity = "world";
    n.subscribe_partition = "agent_*";
  }
  return n;
}

class World {
 public:
  World(const WorldOptions& o, const std::atomic<bool>& stop)
      : options_(o),
        stop_(stop),
        scenario_(loadScenario(o.scenario_path)),
        proximity_(scenario_.obstacles),
        world_(scenario_, &proximity_),
        recorder_(o.out_dir, o.resume),
        announce_listener_(wakeup_),
        command_listener_(wakeup_),
        node_(nodeOptions(o)) {
    for (const std::string& w : scenario_.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    recorder_.setRecording(scenario_.run.record);
    if (o.resume) {
      resumeFromRecord();
    } else {
      recorder_.copyScenario(o.scenario_path);
      for (const AgentParams& a : scenario_.agents) expected_.push_back(a.id);
    }
    announce_type_ = wire::dds::TypeSupport(new wire::Guarded<msg::AnnouncementPubSubType>());
    admission_type_ = wire::dds::TypeSupport(new wire::Guarded<msg::AdmissionPubSubType>());
    sensing_type_ = wire::dds::TypeSupport(new wire::Guarded<msg::SensingSamplePubSubType>());
    command_type_ = wire::dds::TypeSupport(new wire::Guarded<msg::CommandSamplePubSubType>());
    state_type_ = wire::dds::TypeSupport(new wire::Guarded<msg::WorldStatePubSubType>());
    announce_reader_ = node_.reader(node_.topic(wire::kAnnounceTopic, announce_type_),
                                    node_.stateReaderQos(wire::Durability::TransientLocal, 1),
                                    &announce_listener_);
    command_reader_ = node_.reader(node_.topic(wire::kCommandTopic, command_type_), node_.commandReaderQos(),
                                   &command_listener_);
    state_writer_ = node_.writer(node_.topic(wire::kWorldStateTopic, state_type_),
                                 node_.stateWriterQos(wire::Durability::Volatile, 1));
    if (o.ros2) {  // ROS 2's default publisher QoS: reliable, volatile, keep last 10
      poses_type_ = wire::dds::TypeSupport(new wire::ros2::PoseArrayType());
      markers_type_ = wire::dds::TypeSupport(new wire::ros2::MarkerArrayType());
      poses_writer_ = node_.writer(node_.topic(wire::ros2::kPosesTopic, poses_type_),
                                   node_.stateWriterQos(wire::Durability::Volatile, 10));
      markers_writer_ =
          node_.writer(node_.topic(wire::ros2::kMarkersTopic, markers_type_),
                       node_.stateWriterQos(wire::Durability::Volatile, 10));
    }
    if (o.http_port > 0) live_ = std::make_unique<LiveView>(o.http_bind, o.http_port, sceneJson());
  }

  int run() {
    recorder_.onEvents(world_.takeEvents());
    // The writers of the agents the scenario expects are made before they come, so their discovery overlaps the
    // agents' own start-up instead of following each admission (measured: joining 100 processes). The line below
    // says the world is ready for them: scripts/launch starts the agents when it appears, so the world's set-up
    // does not compete with a hundred agents' start-up for the CPU.
    for (int id : expected_) {
      admissionWriter(id);
      sensingWriter(id);
    }
    if (!options_.quiet)
      std::printf("swirl_world: %s, domain %d, %s; waiting for %zu agents\n", scenario_.name.c_str(),
                  options_.domain, options_.realtime ? "realtime" : "lockstep", expected_.size());
    std::fflush(stdout);
    if (!waitForStart()) {
      std::fprintf(stderr, "swirl_world: no agent announced itself within --start-timeout %g s; the run ends "
                           "without a step\n", options_.start_timeout);
      flushEvents();
      finish();
      return 1;
    }
    const long max_steps = std::lround(scenario_.run.duration / scenario_.run.dt);
    std::vector<Command> commands;
    Clock::time_point tick = Clock::now();
    std::FILE* times = options_.step_times.empty() ? nullptr : std::fopen(options_.step_times.c_str(), "w");
    while (!stop_) {
      const Clock::time_point step_began = Clock::now();
      serviceDiscovery();
      publishSensing();
      if (options_.realtime) {
        tick += std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(scenario_.run.dt / options_.time_scale));
        collectUntil(tick, false);
      } else {
        // The first step waits for every first answer (up to start_timeout): an answer proves that discovery has
        // matched both ways, which on a lossy network can take longer than a step's deadline.
        collectUntil(after(first_step_ ? std::max(options_.deadline, options_.start_timeout) : options_.deadline), true);
        first_step_ = false;
      }
      chooseCommands(commands);
      recorder_.onStep(world_, commands);
      mirror(commands, false);
      live(commands, false);
      if (world_.settled() || world_.stepIndex() >= max_steps) break;
      std::vector<Vec3> velocity(commands.size());
      for (std::size_t s = 0; s < commands.size(); ++s) velocity[s] = commands[s].u;
      world_.step(velocity, scenario_.run.dt);
      flushEvents();
      progress();
      if (Clock::now() >= next_summary_) {  // a world killed with SIGKILL still leaves a recent summary
        countInto(recorder_);
        recorder_.writeSummary(world_, false);
        next_summary_ = after(1.0);
      }
      if (times) std::fprintf(times, "%ld,%.9f\n", world_.stepIndex() - 1,
                              std::chrono::duration<double>(Clock::now() - step_began).count());
    }
    if (times) std::fclose(times);
    flushEvents();
    mirror(commands, true);
    live(commands, true);
    finish();
    return 0;
  }

 private:
  // ---- resuming a killed run --------------------------------------------------------------------------------
  /// The world model as the record left it at its last complete step. Agents still moving are expected back
  /// (their announcements are transient-local, so the new world reads them); failed bodies and the agents that
  /// had gone are put back at once.
  void resumeFromRecord() {
    RecordedRun run;
    try {
      run = prepareResume(options_.out_dir);
    } catch (const std::runtime_error& e) {  // a directory that is not a killed run: bad input
      throw ScenarioError(options_.out_dir, 0, "--resume", options_.out_dir, e.what());
    }
    world_.resumeAt(run.step, run.time, run.min_separation, run.overlaps, run.min_obstacle_clearance,
                    run.obstacle_overlaps);
    world_.note(-1, "resume", "from step " + std::to_string(run.step) + " at t = " + std::to_string(run.time) + " s");
    for (const RecordedAgent& r : run.agents) {
      if (r.in_workspace && (r.status == AgentStatus::Active || r.status == AgentStatus::Arrived)) {
        expected_.push_back(r.id);
        recorded_[r.id] = r;
        continue;
      }
      world_.restoreAgent(recordedParams(r), r.position, r.status, r.in_workspace && r.status == AgentStatus::Failed,
                          r.arrival_time, r.path_length, r.max_curvature);
    }
  }

  AgentParams recordedParams(const RecordedAgent& r) const {
    AgentParams p = scenario_.agent_defaults;
    p.id = r.id;
    p.radius = r.radius;
    p.sensing_range = r.sensing_range;
    p.target_radius = r.target_radius;
    p.start = r.start;
    p.goal = r.goal;
    if (r.finish_direction != Vec3::Zero()) {
      p.purpose.kind = PurposeKind::Constant;
      p.purpose.velocity = r.finish_direction;
    }
    return p;
  }

  // ---- joining -----------------------------------------------------------------------------------------
  /// Takes the new announcements; returns how many were taken (each is noted as a join or a refusal).
  int drainAnnouncements() {
    msg::Announcement sample;
    SampleInfo info;
    int taken = 0;
    while (announce_reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++taken;
      try {
        wire::Announced a = wire::fromMessage(sample);
        const auto key = std::make_pair(a.params.id, a.incarnation);
        if (seen_.count(key)) continue;  // an agent repeats its announcement until it is answered
        const auto partitions = writerPartitions(info.publication_handle);
        if (!partitions) {  // discovery has not told yet: take a repeat
          const auto [since, first] = unreported_.emplace(key, Clock::now());
          if (!first && Clock::now() - since->second > std::chrono::seconds(5) && warned_unreported_.insert(key).second)
            world_.note(a.params.id, "announce_waiting",
                        "its announcements come from a writer whose partition discovery has not reported for 5 s; "
                        "it is admitted once it does");
          continue;
        }
        seen_.insert(key);
        if (const std::string why = wrongPartition(a.params.id, *partitions); !why.empty()) {
          world_.note(a.params.id, "announce_rejected", why);
          continue;
        }
        a.params.target_radius = a.params.radius + a.params.sensing_range;
        pending_.push_back({a, wire::participantOf(info.publication_handle)});
        world_.note(a.params.id, "join", "incarnation " + std::to_string(a.incarnation));
      } catch (const wire::InvalidSample& e) {
        world_.note(sample.agent_id(), "announce_rejected", e.what());
      }
    }
    return taken;
  }

  /// The partitions of this writer's publisher, or nullopt while discovery has not reported them. Plain mode has
  /// no partitions and needs none: an empty list. A sample can come in before the report does; the agent repeats
  /// its announcement, so the world waits for the report.
  std::optional<std::vector<std::string>> writerPartitions(const wire::dds::InstanceHandle_t& writer) const {
    if (options_.secure.empty()) return std::vector<std::string>{};
    return node_.writerPartitions().of(writer);
  }

  /// In secure mode, why an announcement for `id` from a writer in these partitions is not the agent's own: access
  /// control lets only agent k's identity publish in partition agent_k, so an id is taken only from its own
  /// partition. Empty when it is (and always in plain mode).
  std::string wrongPartition(int id, const std::vector<std::string>& partitions) const {
    if (options_.secure.empty()) return "";
    const std::string own = "agent_" + std::to_string(id);
    if (std::find(partitions.begin(), partitions.end(), own) != partitions.end()) return "";
    const std::string from = partitions.empty() ? "no partition" : "partition " + partitions.front();
    return "announced as agent " + std::to_string(id) + " from " + from + "; in secure mode an identity speaks only "
           "for its own id (partition " + own + ")";
  }

  /// Waits for the scenario's agents, up to --start-timeout, then admits those that came. False when the timeout
  /// passed and nobody came: there is nothing to run.
  bool waitForStart() {
    const Clock::time_point began = Clock::now();
    const Clock::time_point give_up = after(options_.start_timeout);
    while (!stop_) {
      if (drainAnnouncements() > 0) flushEvents();  // each join or refusal is in events.csv as it happens
      std::set<int> present;
      for (const auto& p : pending_) present.insert(p.first.params.id);
      const bool all = std::all_of(expected_.begin(), expected_.end(), [&](int id) { return present.count(id); });
      if (all || (Clock::now() >= give_up && !pending_.empty())) break;
      if (Clock::now() >= give_up) {  // and nobody came
        if (recorded_.empty()) return false;
        break;  // a resumed run: the agents that did not come back are failed bodies, below
      }
      wakeup_.waitFor(wakeup_.count(), after(0.05));
    }
    const double announced_after = std::chrono::duration<double>(Clock::now() - began).count();
    // Admit in the scenario's order, then the others by id: the same slots as the in-process run.
    std::stable_sort(pending_.begin(), pending_.end(), [&](const auto& a, const auto& b) {
      return rank(a.first.params.id) < rank(b.first.params.id);
    });
    admitPending();
    // Resumed agents that did not come back are failed bodies where the record left them.
    for (const auto& [id, r] : recorded_) {
      const int slot = world_.restoreAgent(recordedParams(r), r.position, r.status, false, r.arrival_time,
                                           r.path_length, r.max_curvature);
      world_.markFailed(slot, !options_.remove_failed, "did not come back after the world restarted");
    }
    recorded_.clear();
    // Lockstep starts once every admitted agent's sensing reader is matched, so step 0 reaches everyone, and every
    // agent's command writer is matched, so its answer to step 0 is not dropped (discovery over a lossy network
    // can take a while).
    const Clock::time_point matched_by = after(std::max(2.0, options_.start_timeout));
    while (!stop_ && Clock::now() < matched_by) {
      bool all = true;
      for (auto& [id, link] : links_) {
        wire::dds::PublicationMatchedStatus st;
        link.sensing->get_publication_matched_status(st);
        all &= st.total_count > 0;  // matched once: one that left has ended (or starves), and has its grace
      }
      // One command writer per agent process: an agent host (swirl_agent --ids) has one for all its agents.
      std::set<std::string> processes;
      for (const auto& [id, link] : links_) processes.insert(link.participant);
      wire::dds::SubscriptionMatchedStatus commands;
      command_reader_->get_subscription_matched_status(commands);
      all &= commands.current_count >= static_cast<int>(processes.size());
      if (all) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!options_.quiet)  // joining is the slow part of a large run: say where its time went
      std::printf("swirl_world: %zu agents announced after %.2f s, admitted and matched after %.2f s; stepping\n",
                  links_.size(), announced_after, std::chrono::duration<double>(Clock::now() - began).count());
    std::fflush(stdout);
    flushEvents();
    return true;
  }

  std::size_t rank(int id) const {
    const auto it = std::find(expected_.begin(), expected_.end(), id);
    return it == expected_.end() ? expected_.size() + static_cast<std::size_t>(id) : static_cast<std::size_t>(it - expected_.begin());
  }

  /// The writer of agent `id` in `writers`, made on first use.
  DataWriter* writerOf(std::map<int, DataWriter*>& writers, int id, const std::string& topic,
                       const wire::dds::TypeSupport& type, const wire::dds::DataWriterQos& qos) {
    auto it = writers.find(id);
    if (it != writers.end()) return it->second;
    return writers[id] = node_.writer(node_.topic(topic, type), qos);
  }
  DataWriter* admissionWriter(int id) {
    return writerOf(admission_writers_, id, wire::admissionTopic(id), admission_type_,
                    node_.stateWriterQos(wire::Durability::TransientLocal, 1));
  }
  DataWriter* sensingWriter(int id) {
    return writerOf(sensing_writers_, id, wire::sensingTopic(id), sensing_type_, node_.stepWriterQos());
  }

  void answer(int id, std::uint64_t incarnation, msg::AdmissionState state, const std::string& reason) {
    msg::Admission m;
    m.agent_id(id);
    m.incarnation(incarnation);
    m.state(state);
    wire::assign(m.reason(), reason);
    admissionWriter(id)->write(&m);
  }

  void admitPending() {
    std::vector<std::tuple<int, std::uint64_t, msg::AdmissionState, std::string>> answers;
    for (auto& [a, participant] : pending_) {
      std::string reason;
      int slot;
      const auto back = recorded_.find(a.params.id);
      if (back != recorded_.end()) {  // resumed: where the record left it, with its measures
        const RecordedAgent& r = back->second;
        slot = world_.restoreAgent(a.params, r.position, r.status, false, r.arrival_time, r.path_length,
                                   r.max_curvature);
        recorded_.erase(back);
      } else if (reason = differsFromScenario(a.params); reason.empty()) {
        slot = world_.addAgent(a.params, &reason, false);
      } else {
        slot = -1;
        world_.note(a.params.id, "reject", reason);
      }
      if (slot < 0) {
        answers.push_back({a.params.id, a.incarnation, msg::REJECTED, reason});
        if (!options_.quiet) std::printf("swirl_world: agent %d rejected: %s\n", a.params.id, reason.c_str());
        continue;
      }
      Link link;
      link.slot = slot;
      link.incarnation = a.incarnation;
      link.participant = participant;
      link.sensing = sensingWriter(a.params.id);
      links_[a.params.id] = link;
      answers.push_back({a.params.id, a.incarnation, msg::ADMITTED, ""});
    }
    if (!pending_.empty()) world_.updateAdmissions();
    pending_.clear();
    // Record first, then answer: an agent that is refused exits at once, and its refusal must be in events.csv
    // by then.
    if (!answers.empty()) flushEvents();
    for (const auto& [id, incarnation, state, reason] : answers) answer(id, incarnation, state, reason);
  }

  /// The world owns the scenario: an agent it lists must announce its entry (radius, delta, sensing range, start,
  /// goal, cooperation), or a lockstep run would not be the scenario's. Returns why not, or empty. Agents the
  /// scenario does not list bring their own values.
  std::string differsFromScenario(const AgentParams& announced) const {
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

  void serviceDiscovery() {
    drainAnnouncements();
    admitPending();
    handleLostWriters();
    warnIncompatible();
  }

  /// A command or announcement writer that cannot match (a liveliness lease longer than ours, a data
  /// representation other than XCDR1) would look like an agent that never answers or never comes: say why, once
  /// per writer.
  void warnIncompatible() {
    for (auto [listener, what] : {std::pair{&command_listener_, "command"}, {&announce_listener_, "announcement"}}) {
      const auto [count, policy] = listener->takeIncompatible();
      if (count <= 0) continue;
      std::string reason = "incompatible QoS policy " + std::to_string(policy);
      if (policy == wire::dds::LIVELINESS_QOS_POLICY_ID)
        reason = "their liveliness lease is longer than the world's --liveliness " +
                 std::to_string(options_.liveliness_lease) + " s; give both the same value";
      if (policy == wire::dds::DATAREPRESENTATION_QOS_POLICY_ID)
        reason = "their data representation is not XCDR1; swirl's types are read as XCDR1 (XCDR_DATA_REPRESENTATION) "
                 "only";
      const std::string why =
          std::to_string(count) + " " + what + " writer(s) cannot match the world's reader: " + reason;
      std::fprintf(stderr, "swirl_world: warning: %s\n", why.c_str());
      world_.note(-1, "incompatible_qos", why);
    }
  }

  // ---- failing and leaving -------------------------------------------------------------------------------
  /// A lost writer fails every agent of its process (one, or all those of an agent host, swirl_agent --ids), but
  /// a loss before an agent's first answer only starts a grace: a process starved past its lease in a start-up
  /// storm runs on and is discovered again, and Fast DDS never reports a writer that has written nothing alive
  /// again. Until its first answer the world cannot tell such an agent from a dead one.
  void handleLostWriters() {
    for (const auto& lost : command_listener_.takeLostWriters()) {
      const std::string participant = wire::participantOf(lost.handle);
      for (auto it = links_.begin(); it != links_.end();) {
        const auto next = std::next(it);
        Link& link = it->second;
        if (link.participant == participant) {
          if (!world_.agents()[link.slot].moving()) {
            drop(it);  // arrived or failed already: only its writers go
          } else if (link.heard) {
            failLost(it, "liveliness lost (no sign of life for " + seconds(options_.liveliness_lease) + ")");
          } else if (!link.lapsed_at) {
            link.lapsed_at = lost.at;
            world_.note(it->first, "lapse",
                        std::string(lost.gone ? "its participant's lease ran out" : "liveliness lost") +
                            " before its first answer: it has " + seconds(lapseGrace()) +
                            " to answer before it is taken for failed");
          }
        }
        it = next;
      }
    }
  }

  /// As long as the first step waits for a first answer.
  double lapseGrace() const { return std::max(options_.deadline, options_.start_timeout); }

  void failLost(std::map<int, Link>::iterator it, const std::string& why) {
    world_.markFailed(it->second.slot, !options_.remove_failed, why);
    drop(it);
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
  void reviveSilentLinks() {
    const Clock::time_point now = Clock::now();
    if (now < next_silence_check_) return;
    // Time the world itself was not listening (stopped, or busy before the first step) is nobody's silence.
    if (const auto gap = now - next_silence_check_; gap > std::chrono::milliseconds(500))
      for (auto& entry : links_)
        if (entry.second.awaited_since) entry.second.awaited_since = std::min(now, *entry.second.awaited_since + gap);
    next_silence_check_ = now + std::chrono::milliseconds(100);
    // Only past its lease is a participant known to live: a killed agent is silent too, until its lease ends (and
    // the lease check may be late), so the silence must also last two leases.
    const double silence = std::max(options_.rematch_after, 2.0 * options_.liveliness_lease);
    for (auto it = links_.begin(); it != links_.end();) {
      const auto next = std::next(it);
      Link& link = it->second;
      const int id = it->first;
      if (link.lapsed_at && world_.agents()[link.slot].moving() &&
          now - *link.lapsed_at > std::chrono::duration<double>(lapseGrace())) {
        failLost(it, "liveliness lost before its first answer, and no answer within " + seconds(lapseGrace()));
        it = next;
        continue;
      }
      const double waited = link.awaited_since ? std::chrono::duration<double>(now - *link.awaited_since).count() : 0;
      const double round = link.heard ? silence : silence * (1 << link.rematches);
      if (world_.agents()[link.slot].moving() && waited > round) {
        if (link.rematches < kMaxRematches) {
          ++link.rematches;
          link.awaited_since = now;
          node_.destroy(link.sensing);
          sensing_writers_.erase(id);
          link.sensing = sensingWriter(id);
          world_.note(id, "rematch",
                      "no command for " + seconds(waited) + " while its participant lives" +
                          (link.heard ? "" : ", never heard yet") + ": sensing writer re-made (" +
                          std::to_string(link.rematches) + " of " + std::to_string(kMaxRematches) + ")");
        } else if (link.heard) {
          world_.markFailed(link.slot, !options_.remove_failed,
                            "silent for " + seconds(waited) + " after " + std::to_string(kMaxRematches) +
                                " re-made sensing writers (its participant lives)");
          drop(it);
        }
      }
      it = next;
    }
  }

  /// Forgets an agent that failed or left: its sensing writer and its admission writer go (a process that comes
  /// back with the same id announces again and gets new ones).
  void drop(std::map<int, Link>::iterator it) {
    sent_.erase(it->first);
    node_.destroy(it->second.sensing);
    sensing_writers_.erase(it->first);
    if (auto a = admission_writers_.find(it->first); a != admission_writers_.end()) {
      node_.destroy(a->second);
      admission_writers_.erase(a);
    }
    node_.destroyTopic(wire::sensingTopic(it->first));
    node_.destroyTopic(wire::admissionTopic(it->first));
    links_.erase(it);
  }

  // ---- commands ----------------------------------------------------------------------------------------
  /// Logs the first ten refusals of each kind for each id, and counts them all.
  void refuse(int id, const std::string& why) {
    if (++refusals_[{id, why.substr(0, why.find(" (got"))}] <= 10) world_.note(id, "command_rejected", why);
    ++refused_total_;
  }

  void drainCommands(std::uint64_t step) {
    msg::CommandSample sample;
    SampleInfo info;
    while (command_reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      wire::CommandIn c;
      try {
        c = wire::fromMessage(sample, {1e6, options_.max_command_speed, 1e3});
      } catch (const wire::InvalidSample& e) {
        refuse(sample.agent_id(), e.what());
        continue;
      }
      auto it = links_.find(c.id);
      if (it == links_.end()) {
        // The other copies of a leave already done (an agent writes five, since commands are best-effort).
        if (c.leaving && gone_.count({c.id, c.incarnation})) continue;
        refuse(c.id, "no admitted agent has id " + std::to_string(c.id));
        continue;
      }
      Link& link = it->second;
      if (c.incarnation != link.incarnation || wire::participantOf(info.publication_handle) != link.participant) {
        refuse(c.id, "command from another process than the admitted agent " + std::to_string(c.id));
        continue;
      }
      if (c.leaving) {
        world_.markLeft(link.slot, "the agent left");
        gone_.insert({c.id, c.incarnation});
        drop(it);
        continue;
      }
      if (!world_.agents()[link.slot].moving()) continue;
      link.awaited_since.reset();
      link.heard = true;
      link.lapsed_at.reset();
      link.rematches = 0;
      if (options_.realtime) {
        link.latest = c.command;
        link.latest_at = Clock::now();
        link.has_latest = true;
      } else if (c.step == step) {
        link.answer = c.command;
      } else if (c.step > step) {  // an answer to a step not yet sent: corrupt or out of order
        refuse(c.id, "command for step " + std::to_string(c.step) + ", ahead of the world's step " +
                         std::to_string(step));
      } else {
        ++late_total_;  // an answer to an older step (a re-send crossed it): harmless, counted
      }
    }
  }

  bool everyoneAnswered() const {
    for (const auto& [id, link] : links_)
      if (world_.agents()[link.slot].moving() && !link.answer) return false;
    return true;
  }

  /// Collects commands until the deadline, or until every live agent has answered (lockstep). Sensing and
  /// commands are best-effort, so in lockstep a silent agent gets its sensing again every `kResend`.
  void collectUntil(Clock::time_point deadline, bool until_all) {
    constexpr double kResend = 0.02;  // [s]
    const auto step = static_cast<std::uint64_t>(world_.stepIndex());
    Clock::time_point resend = std::min(deadline, after(kResend));
    while (!stop_) {
      const unsigned long seen = wakeup_.count();
      drainCommands(step);
      handleLostWriters();
      reviveSilentLinks();
      if (until_all && everyoneAnswered()) return;
      const Clock::time_point now = Clock::now();
      if (now >= deadline) return;
      if (until_all && now >= resend) {
        for (auto& [id, link] : links_)
          if (world_.agents()[link.slot].moving() && !link.answer) link.sensing->write(&sent_[id]);
        resend = std::min(deadline, after(kResend));
      }
      wakeup_.waitFor(seen, resend);
    }
  }

  void chooseCommands(std::vector<Command>& out) {
    out.assign(world_.agents().size(), Command{});
    const Clock::time_point now = Clock::now();
    bool every_answer = !options_.realtime;  // a lockstep step with every live agent's answer is repeatable
    for (auto& [id, link] : links_) {
      if (world_.agents()[link.slot].moving() && !link.answer) every_answer = false;
      if (options_.realtime) {
        if (!link.has_latest) continue;
        // A stale command is held for `hold`, then decays linearly to zero over `decay`.
        const double age = std::chrono::duration<double>(now - link.latest_at).count();
        const double gain = std::clamp(1.0 - (age - options_.hold) / options_.decay, 0.0, 1.0);
        Command c = link.latest;
        c.u *= gain;
        out[link.slot] = c;
      } else if (link.answer) {
        out[link.slot] = *link.answer;
        link.answer.reset();
      }  // no answer by the deadline: the agent holds still this step
    }
    // Only then is the step a deterministic map of the state, so that a fixed point or a cycle shows a deadlock.
    world_.setRepeatable(every_answer);
  }

  // ---- what observers see: the ROS 2 mirror and the live view --------------------------------------------
  /// The bodies in the workspace now, with the control applied to each.
  std::vector<wire::MirroredBody> presentBodies(const std::vector<Command>& commands) const {
    std::vector<wire::MirroredBody> bodies;
    for (std::size_t s = 0; s < world_.agents().size(); ++s) {
      const AgentRecord& a = world_.agents()[s];
      if (!a.present()) continue;
      wire::MirroredBody b;
      b.id = a.params.id;
      b.position = a.position;
      if (s < commands.size()) b.velocity = commands[s].u;
      b.radius = a.params.radius;
      b.ring_radius = a.params.radius + a.params.sensing_range;
      b.status = toString(a.status);
      bodies.push_back(b);
    }
    return bodies;
  }

  /// True at most once every `interval` wall seconds (and always when `last`); `next` keeps the time.
  static bool due(Clock::time_point& next, double interval, bool last) {
    const Clock::time_point now = Clock::now();
    if (!last && now < next) return false;
    next = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval));
    return true;
  }

  // ---- the ROS 2 mirror ----------------------------------------------------------------------------------
  /// Publishes the present bodies as a PoseArray and a MarkerArray, at most ros2_rate times a second (always
  /// when `last`).
  void mirror(const std::vector<Command>& commands, bool last) {
    if (!poses_writer_ || !due(next_mirror_, 1.0 / options_.ros2_rate, last)) return;
    const std::vector<wire::MirroredBody> bodies = presentBodies(commands);
    wire::ros2::PoseArray poses = wire::toPoseArray(world_.time(), bodies);
    poses_writer_->write(&poses);
    wire::ros2::MarkerArray markers = wire::toMarkerArray(world_.time(), scenario_.dimension, scenario_.workspace_min,
                                                          scenario_.workspace_max, scenario_.obstacles, bodies);
    markers_writer_->write(&markers);
  }

  void countInto(RunRecorder& r) const {
    r.setCounter("commands_refused", refused_total_);
    r.setCounter("commands_late", late_total_);
  }

  // ---- the live view -------------------------------------------------------------------------------------
  std::string sceneJson() const {
    nlohmann::json j;
    j["name"] = scenario_.name;
    j["dimension"] = scenario_.dimension;
    j["workspace"] = {{"min", {scenario_.workspace_min.x(), scenario_.workspace_min.y()}},
                      {"max", {scenario_.workspace_max.x(), scenario_.workspace_max.y()}}};
    j["obstacles"] = nlohmann::json::array();
    for (const Obstacle& ob : scenario_.obstacles) {
      if (const auto* c = std::get_if<Sphere>(&ob))
        j["obstacles"].push_back({{"type", "circle"}, {"center", {c->center.x(), c->center.y()}}, {"radius", c->radius}});
      else if (const auto* b = std::get_if<Box>(&ob))
        j["obstacles"].push_back({{"type", "box"}, {"min", {b->min.x(), b->min.y()}}, {"max", {b->max.x(), b->max.y()}}});
      else if (const auto* p = std::get_if<ConvexPolygon>(&ob)) {
        nlohmann::json v = nlohmann::json::array();
        for (const Vec3& q : p->vertices) v.push_back({q.x(), q.y()});
        j["obstacles"].push_back({{"type", "polygon"}, {"vertices", v}});
      }
    }
    return j.dump();
  }

  /// Hands the live view the bodies present now, at most 20 times a second (always when `last`).
  void live(const std::vector<Command>& commands, bool last) {
    if (!live_ || !due(next_live_, 0.05, last)) return;
    nlohmann::json j;
    j["time"] = world_.time();
    j["step"] = world_.stepIndex();
    j["finished"] = last;
    j["agents"] = nlohmann::json::array();
    for (const wire::MirroredBody& b : presentBodies(commands)) {
      const double speed = b.velocity.norm();
      j["agents"].push_back({{"id", b.id}, {"x", b.position.x()}, {"y", b.position.y()}, {"z", b.position.z()},
                             {"radius", b.radius}, {"ring", b.ring_radius}, {"status", b.status},
                             {"speed", std::isfinite(speed) ? speed : 0.0}});
    }
    j["events"] = nlohmann::json::array();
    for (const auto& [seq, e] : live_events_)
      j["events"].push_back({{"seq", seq}, {"time", e.time}, {"id", e.id}, {"kind", e.kind}, {"detail", e.detail}});
    live_->publish(j.dump());
  }

  // ---- sensing and state ---------------------------------------------------------------------------------
  void publishSensing() {
    world_.senseAll(sensing_);
    const auto step = static_cast<std::uint64_t>(world_.stepIndex());
    for (auto& [id, link] : links_) {
      const AgentRecord& a = world_.agents()[link.slot];
      if (!a.moving()) continue;
      sent_[id] = wire::toMessage(id, step, world_.time(), a.position, sensing_[link.slot]);
      link.sensing->write(&sent_[id]);
      if (!link.awaited_since) link.awaited_since = Clock::now();
    }
  }

  void flushEvents() {
    std::vector<Event> events = world_.takeEvents();
    recorder_.onEvents(events);
    msg::WorldState state;
    state.step(static_cast<std::uint64_t>(world_.stepIndex()));
    state.time(world_.time());
    for (const AgentRecord& a : world_.agents()) {
      if (a.status == AgentStatus::Rejected) continue;
      msg::AgentState s;
      s.agent_id(a.params.id);
      s.position(wire::toMessage(a.position));
      wire::assign(s.status(), toString(a.status));
      state.agents().push_back(s);
    }
    for (const Event& e : events) {
      if (live_ && e.kind != "contact") {  // the last 100 events for the live view's log
        live_events_.emplace_back(live_seq_++, e);
        if (live_events_.size() > 100) live_events_.pop_front();
        next_live_ = Clock::now();  // show it now
      }
      msg::EventRecord r;
      r.agent_id(e.id);
      wire::assign(r.kind(), e.kind);
      wire::assign(r.detail(), e.detail);
      state.events().push_back(r);
      if (!options_.quiet && e.kind != "arrive" && e.kind != "join")
        std::printf("swirl_world: t = %.3f s: agent %d %s%s%s\n", e.time, e.id, e.kind.c_str(),
                    e.detail.empty() ? "" : ": ", e.detail.c_str());
    }
    state_writer_->write(&state);
    std::fflush(stdout);
  }

  /// On a terminal, one progress line kept up to date; silent otherwise (a launcher's log, a pipe).
  void progress() {
    if (options_.quiet || !on_terminal_) return;
    const Clock::time_point now = Clock::now();
    if (now < next_progress_) return;
    next_progress_ = now + std::chrono::milliseconds(250);
    std::map<std::string, int> counts;
    for (const AgentRecord& a : world_.agents()) ++counts[toString(a.status)];
    std::printf("\rswirl_world: t = %8.2f s, step %ld  arrived %d  active %d  failed %d  deadlocked %d ",
                world_.time(), world_.stepIndex(), counts["arrived"], counts["active"], counts["failed"],
                counts["deadlocked"]);
    std::fflush(stdout);
    progress_shown_ = true;
  }

  void finish() {
    if (progress_shown_) std::printf("\n");
    countInto(recorder_);
    recorder_.writeSummary(world_);
    for (const auto& [id, link] : links_) {
      const AgentRecord& a = world_.agents()[link.slot];
      answer(id, link.incarnation, msg::RUN_FINISHED, toString(a.status));
    }
    for (const auto& [id, writer] : admission_writers_)
      writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2.0));
    if (!options_.quiet) {
      std::map<std::string, int> counts;
      for (const AgentRecord& a : world_.agents()) ++counts[toString(a.status)];
      std::printf("swirl_world: finished at t = %.3f s after %ld steps:", world_.time(), world_.stepIndex());
      for (const auto& [status, n] : counts) std::printf(" %s %d", status.c_str(), n);
      std::printf("; min separation %.4f m, %ld overlaps; %ld commands refused\nrun directory: %s\n",
                  world_.minSeparation(), world_.overlaps(), refused_total_, options_.out_dir.c_str());
    }
  }

  const WorldOptions& options_;
  const std::atomic<bool>& stop_;
  Scenario scenario_;
  FclProximity proximity_;
  WorldModel world_;
  RunRecorder recorder_;
  std::set<std::pair<int, std::uint64_t>> gone_;  ///< (id, incarnation) of the agents that left
  /// Secure mode: announcements whose writer's partition is not reported yet, since when; and those warned of.
  std::map<std::pair<int, std::uint64_t>, Clock::time_point> unreported_;
  std::set<std::pair<int, std::uint64_t>> warned_unreported_;
  std::vector<int> expected_;

  // The listeners outlive the node, whose destructor deletes the readers that call them.
  wire::Wakeup wakeup_;
  wire::SignallingListener announce_listener_;
  wire::SignallingListener command_listener_;
  wire::Node node_;
  wire::dds::TypeSupport announce_type_, admission_type_, sensing_type_, command_type_, state_type_;
  DataReader* announce_reader_ = nullptr;
  DataReader* command_reader_ = nullptr;
  DataWriter* state_writer_ = nullptr;
  std::map<int, DataWriter*> admission_writers_;
  std::map<int, DataWriter*> sensing_writers_;  ///< by agent id, made ahead for the expected agents
  wire::dds::TypeSupport poses_type_, markers_type_;
  DataWriter* poses_writer_ = nullptr;    ///< null unless --ros2
  DataWriter* markers_writer_ = nullptr;
  Clock::time_point next_mirror_ = Clock::now();
  std::unique_ptr<LiveView> live_;  ///< null unless --http
  std::deque<std::pair<long, Event>> live_events_;
  long live_seq_ = 0;
  Clock::time_point next_live_ = Clock::now();

  std::set<std::pair<int, std::uint64_t>> seen_;
  std::vector<std::pair<wire::Announced, std::string>> pending_;
  std::map<int, Link> links_;
  std::vector<Sensing> sensing_;
  std::map<int, msg::SensingSample> sent_;  ///< this step's sensing, by id, for re-sends
  std::map<std::pair<int, std::string>, long> refusals_;
  long refused_total_ = 0;
  long late_total_ = 0;
  bool first_step_ = true;
  std::map<int, RecordedAgent> recorded_;  ///< --resume: agents expected back, by id
  Clock::time_point next_progress_ = Clock::now();
  const bool on_terminal_ = isatty(STDOUT_FILENO);
  bool progress_shown_ = false;
  Clock::time_point next_summary_ = Clock::now();
  Clock::time_point next_silence_check_ = Clock::now();
};

}  // namespace

int runWorld(const WorldOptions& options, const std::atomic<bool>& stop) {
  World world(options, stop);
  return world.run();
}

}  // namespace swirl
