#include "world_node.hpp"

#include "admission.hpp"
#include "agent_links.hpp"
#include "command_inbox.hpp"
#include "liveness.hpp"
#include "observers.hpp"
#include "resume.hpp"
#include "steady_clock.hpp"
#include "swirl/proximity.hpp"
#include "wire/adapter.hpp"
#include "wire/node.hpp"
#include "wire/type_support.hpp"

#include "swirl/recorder.hpp"
#include "swirl/world_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <thread>

namespace swirl {
namespace {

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

/// The scenario, if the world can run it with these options: robots and shapes (the robot wire) run in lockstep
/// and from the start only.
Scenario runnableScene(Scenario s, const WorldOptions& o) {
  if (!onRobotWire(s) || !(o.realtime || o.resume)) return s;
  const bool robots = hasRobots(s);
  std::string field = robots ? "agent_defaults.dynamics.model" : "agent_defaults.shape.type";
  std::string value = robots ? modelName(s.agent_defaults.dynamics.kind)
                             : s.agent_defaults.shape.kind == ShapeKind::Box ? "box" : "capsule";
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const AgentParams& a = s.agents[i];
    if (robots ? hasInertia(a) : a.shape.kind != ShapeKind::Disc) {
      field = "agents[" + std::to_string(i) + "]." + (robots ? "dynamics.model" : "shape.type");
      value = robots ? modelName(a.dynamics.kind) : a.shape.kind == ShapeKind::Box ? "box" : "capsule";
      break;
    }
  }
  throw ScenarioError(s.source, 0, field, value,
                      std::string("swirl_world runs robots and shapes in lockstep and from the start only, not "
                                  "with ") +
                          (o.realtime ? "--mode realtime" : "--resume") + "; swirl_sim runs this scene too");
}

/// The world process: it steps the ground truth, and each step sends every agent its sensing and waits for its
/// command. Its roles each have a class: Admission, Liveness, CommandInbox and Observers; AgentLinks holds what
/// they share about each agent.
class World {
 public:
  World(const WorldOptions& o, const std::atomic<bool>& stop)
      : options_(o),
        stop_(stop),
        scenario_(runnableScene(loadScenario(o.scenario_path), o)),
        robots_(onRobotWire(scenario_)),
        proximity_(scenario_.obstacles),
        model_(scenario_, &proximity_),
        recorder_(o.out_dir, o.resume, hasRobots(scenario_)),
        announce_listener_(wakeup_),
        command_listener_(wakeup_, true),
        node_(nodeOptions(o)),
        links_(node_, robots_),
        admission_(o, scenario_, model_, node_, links_, announce_listener_, [this] { recordEvents(); }),
        liveness_(o, model_, links_, command_listener_, announce_listener_, node_.discovery(), robots_),
        inbox_(o, stop, model_, node_, links_, liveness_, wakeup_, command_listener_, robots_, scenario_.run.dt),
        observers_(o, scenario_, model_, node_),
        state_type_(new wire::Guarded<msg::WorldStatePubSubType>()) {
    for (const std::string& w : scenario_.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    recorder_.setRecording(scenario_.run.record);
    if (o.resume) {
      for (const RecordedAgent& r : restoreRecordedRun(o.out_dir, scenario_, model_)) admission_.expectBack(r);
    } else {
      recorder_.copyScenario(o.scenario_path);
      for (const AgentParams& a : scenario_.agents) admission_.expect(a.id);
    }
    state_writer_ = node_.writer(node_.topic(wire::kWorldStateTopic, state_type_),
                                 node_.stateWriterQos(wire::Durability::Volatile, 1));
  }

  int run() {
    recorder_.onEvents(model_.takeEvents());
    // The writers of the agents the scenario expects are made before they come, so their discovery overlaps the
    // agents' own start-up instead of following each admission (measured: joining 100 processes). The line below
    // says the world is ready for them: scripts/launch starts the agents when it appears, so the world's set-up
    // does not compete with a hundred agents' start-up for the CPU.
    for (int id : admission_.expected()) links_.prepareWriters(id);
    if (!options_.quiet)
      std::printf("swirl_world: %s, domain %d, %s; waiting for %zu agents\n", scenario_.name.c_str(),
                  options_.domain, options_.realtime ? "realtime" : "lockstep", admission_.expected().size());
    std::fflush(stdout);
    if (!waitForStart()) {
      std::fprintf(stderr, "swirl_world: no agent announced itself within --start-timeout %g s, or every one that "
                           "did was refused; the run ends without a step\n", options_.start_timeout);
      recordEvents();
      finish();
      return 1;
    }
    std::vector<Command> commands;
    std::FILE* times = options_.step_times.empty() ? nullptr : std::fopen(options_.step_times.c_str(), "w");
    stepUntilDone(commands, times);
    if (times) std::fclose(times);
    recordEvents();
    observers_.onEnd(commands);
    finish();
    return 0;
  }

 private:
  void stepUntilDone(std::vector<Command>& commands, std::FILE* times) {
    const long max_steps = std::lround(scenario_.run.duration / scenario_.run.dt);
    Clock::time_point tick = Clock::now();
    bool first_step = true;
    while (!stop_) {
      const Clock::time_point step_began = Clock::now();
      serviceDiscovery();
      publishSensing();
      if (options_.realtime) {
        tick += std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(scenario_.run.dt / options_.time_scale));
        inbox_.collectUntil(tick, Collect::UntilDeadline);
      } else {
        // The first step waits for every first answer (up to start_timeout): an answer proves that discovery has
        // matched both ways, which on a lossy network can take longer than a step's deadline.
        const double wait = first_step ? std::max(options_.deadline, options_.start_timeout) : options_.deadline;
        inbox_.collectUntil(after(wait), Collect::UntilAllAnswered);
        first_step = false;
      }
      inbox_.chooseCommands(commands);
      recorder_.onStep(model_, commands);
      observers_.onStep(commands);
      if (model_.settled() || model_.stepIndex() >= max_steps) break;
      std::vector<Vec3> actuation(commands.size());
      for (std::size_t s = 0; s < commands.size(); ++s) actuation[s] = commands[s].actuation;
      model_.step(actuation, scenario_.run.dt);
      recordEvents();
      observers_.progress();
      if (Clock::now() >= next_summary_) {  // a world killed with SIGKILL still leaves a recent summary
        inbox_.countInto(recorder_);
        recorder_.writeSummary(model_, false);
        next_summary_ = after(1.0);
      }
      if (times) std::fprintf(times, "%ld,%.9f\n", model_.stepIndex() - 1, secondsSince(step_began));
    }
  }

  /// Waits for the scenario's agents, up to --start-timeout, then admits those that came. False when the timeout
  /// passed and nobody came, or every one that came was refused: there is nothing to run.
  bool waitForStart() {
    const Clock::time_point began = Clock::now();
    const Clock::time_point give_up = after(options_.start_timeout);
    while (!stop_) {
      if (admission_.drainAnnouncements() > 0) {  // each join or refusal is in events.csv at once
        admission_.refuseEarly();
        recordEvents();
      }
      if (admission_.allExpectedAnnounced() || (Clock::now() >= give_up && admission_.anyAnnounced())) break;
      if (Clock::now() >= give_up) {  // and nobody came
        if (!admission_.awaitsResumedAgents()) return false;
        break;  // a resumed run: the agents that did not come back are failed bodies, below
      }
      wakeup_.waitFor(wakeup_.count(), after(0.05));
    }
    const double announced_after = secondsSince(began);
    admission_.admitAtStart();
    admission_.noteAbsent(announced_after);
    admission_.failThoseNotBack();
    awaitMatches();
    if (!options_.quiet)  // joining is the slow part of a large run: say where its time went
      std::printf("swirl_world: %zu agents announced after %.2f s, admitted and matched after %.2f s; stepping\n",
                  links_.all().size(), announced_after, secondsSince(began));
    std::fflush(stdout);
    recordEvents();
    return true;
  }

  /// Lockstep starts once every admitted agent's sensing reader is matched, so step 0 reaches everyone, and every
  /// agent's command writer is matched, so its answer to step 0 is not dropped (discovery over a lossy network can
  /// take a while).
  void awaitMatches() {
    const Clock::time_point matched_by = after(std::max(2.0, options_.start_timeout));
    while (!stop_ && Clock::now() < matched_by) {
      bool all = true;
      for (auto& [id, link] : links_.all()) {
        wire::dds::PublicationMatchedStatus st;
        link.sensing_writer->get_publication_matched_status(st);
        all &= st.total_count > 0;  // matched once: one that left has ended (or starves), and has its grace
      }
      // One command writer per agent process: an agent host (swirl_agent --ids) has one for all its agents.
      std::set<std::string> processes;
      for (const auto& [id, link] : links_.all()) processes.insert(link.participant);
      all &= inbox_.matchedWriters() >= static_cast<int>(processes.size());
      if (all) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  void serviceDiscovery() {
    admission_.drainAnnouncements();
    admission_.admitPending();
    liveness_.handleLostWriters();
    liveness_.warnIncompatible();
  }

  void publishSensing() {
    model_.senseAll(sensing_);
    const auto step = static_cast<std::uint64_t>(model_.stepIndex());
    for (auto& [id, link] : links_.all()) {
      const AgentRecord& a = model_.agents()[link.slot];
      if (!a.moving()) continue;
      if (robots_)
        links_.sendSensing(id, wire::toRobotMessage(id, step, model_.time(), a.position, a.motion, sensing_[link.slot]));
      else
        links_.sendSensing(id, wire::toMessage(id, step, model_.time(), a.position, sensing_[link.slot]));
      if (!link.awaited_since) link.awaited_since = Clock::now();
    }
  }

  /// The model's new events into the record, to the observers, and on swirl/world_state with every body's state.
  void recordEvents() {
    std::vector<Event> events = model_.takeEvents();
    recorder_.onEvents(events);
    msg::WorldState state;
    state.step(static_cast<std::uint64_t>(model_.stepIndex()));
    state.time(model_.time());
    for (const AgentRecord& a : model_.agents()) {
      if (a.status == AgentStatus::Rejected) continue;
      msg::AgentState s;
      s.agent_id(a.params.id);
      s.position(wire::toMessage(a.position));
      wire::assign(s.status(), toString(a.status));
      state.agents().push_back(s);
    }
    for (const Event& e : events) {
      msg::EventRecord r;
      r.agent_id(e.id);
      wire::assign(r.kind(), toString(e.kind));
      wire::assign(r.detail(), e.detail);
      state.events().push_back(r);
    }
    observers_.onEvents(events);
    state_writer_->write(&state);
    std::fflush(stdout);
  }

  void finish() {
    observers_.endProgress();
    inbox_.countInto(recorder_);
    recorder_.writeSummary(model_);
    for (const auto& [id, link] : links_.all())
      links_.reply(id, link.incarnation, msg::RUN_FINISHED, toString(model_.agents()[link.slot].status));
    links_.awaitReplies(2.0);
    if (!options_.quiet) {
      std::map<std::string, int> counts;
      for (const AgentRecord& a : model_.agents()) ++counts[toString(a.status)];
      std::printf("swirl_world: finished at t = %.3f s after %ld steps:", model_.time(), model_.stepIndex());
      for (const auto& [status, n] : counts) std::printf(" %s %d", status.c_str(), n);
      std::printf("; min separation %.4f m, %ld overlaps; %ld commands refused\nrun directory: %s\n",
                  model_.minSeparation(), model_.overlaps(), inbox_.refusedTotal(), options_.out_dir.c_str());
    }
  }

  const WorldOptions& options_;
  const std::atomic<bool>& stop_;
  Scenario scenario_;
  bool robots_;  ///< a scene with robots or shapes: the robot wire (docs/interface.md)
  FclProximity proximity_;
  WorldModel model_;
  RunRecorder recorder_;
  // The listeners outlive the node, whose destructor deletes the readers that call them.
  wire::Wakeup wakeup_;
  wire::SignallingListener announce_listener_;
  wire::SignallingListener command_listener_;
  wire::Node node_;
  AgentLinks links_;
  Admission admission_;
  Liveness liveness_;
  CommandInbox inbox_;
  Observers observers_;
  wire::dds::TypeSupport state_type_;
  wire::dds::DataWriter* state_writer_ = nullptr;
  std::vector<Sensing> sensing_;
  Clock::time_point next_summary_ = Clock::now();
};

}  // namespace

int runWorld(const WorldOptions& options, const std::atomic<bool>& stop) {
  World world(options, stop);
  return world.run();
}

}  // namespace swirl
