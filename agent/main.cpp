// swirl_agent: one agent per process, or many in one process with --ids (host mode). Each agent reads only its own
// sensing, computes u with the common/ controller, and publishes its command; it never reads anything about other
// agents beyond what the world senses for it.
//
// Exit status: 0 when it arrived or left; 2 for bad input; 3 when the world rejected it; 4 when the run ended
// with the agent not arrived; 1 for other failures. A host of many agents exits 3 if one was rejected, else 4 if
// one did not arrive, else 0.

#include "wire/adapter.hpp"
#include "wire/node.hpp"
#include "wire/type_support.hpp"

#include "swirl/agent_flags.hpp"
#include "swirl/controller.hpp"
#include "swirl/planner.hpp"
#include "swirl/scenario.hpp"
#include "swirl/agent_memory.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "swirl/cli.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

namespace {

using swirl::cli::kBadInput;
using swirl::cli::kFailure;
using swirl::cli::kSuccess;
/// The agent's own exit statuses (docs/interface.md), beyond swirl::cli's.
constexpr int kRejected = 3;       ///< the world refused it
constexpr int kRunEndedFirst = 4;  ///< the run ended before it arrived

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;
using swirl::Vec3;
namespace dds = swirl::wire::dds;

/// Wakes the main loop with the index of each hosted agent that has something to read. Listeners only push;
/// no controller code runs on a DDS thread.
class ReadyQueue {
 public:
  explicit ReadyQueue(std::size_t n) : queued_(n, 0) {}
  void push(std::size_t index) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (queued_[index]) return;
      queued_[index] = 1;
      ready_.push_back(index);
    }
    wakeup.notify();
  }
  std::vector<std::size_t> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::size_t> out;
    out.swap(ready_);
    for (std::size_t i : out) queued_[i] = 0;
    return out;
  }
  swirl::wire::Wakeup wakeup;

 private:
  std::mutex mutex_;
  std::vector<char> queued_;
  std::vector<std::size_t> ready_;
};

class ReadyListener : public dds::DataReaderListener {
 public:
  ReadyListener(ReadyQueue& queue, std::size_t index) : queue_(queue), index_(index) {}
  void on_data_available(dds::DataReader*) override { queue_.push(index_); }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus&) override { queue_.push(index_); }

 private:
  ReadyQueue& queue_;
  std::size_t index_;
};

/// One agent of this process: its controller, its own admission and sensing topics, and where it stands.
struct HostedAgent {
  HostedAgent(const swirl::AgentParams& p, double deadlock_window, ReadyQueue& queue, std::size_t index)
      : params(p), incarnation(std::random_device{}() * 4294967296ULL + std::random_device{}()), listener(queue, index),
        memory(p, deadlock_window) {}
  swirl::AgentParams params;
  std::uint64_t incarnation;
  ReadyListener listener;  // outlives the readers: the node is destroyed first (see AgentHost)
  dds::DataReader* admission_reader = nullptr;
  dds::DataReader* sensing_reader = nullptr;
  std::unique_ptr<swirl::HarmonicPlanner> planner;
  swirl::AgentMemory memory;  ///< which neighbours hold still and when it gives way, from its own samples
  bool admitted = false;
  bool answered = false;  ///< the world replied to its announcement: admitted or rejected
  int exit_code = -1;  ///< >= 0 once done: 0 arrived or left, 3 rejected, 4 the run ended without it arriving
  bool waiting_for_world = false;
  Clock::time_point last_sensing = Clock::now();
  Clock::time_point next_announce = Clock::now();
  std::int32_t sensing_writers_seen = 0;  ///< writers ever matched on my sensing topic
  long answers = 0;                       ///< commands written
};

/// Faults a test can inject (--fault): a stand-in for a one-sided match, a controller that hangs after its first 20
/// answers, a stand-in for a handshake that never completes (the first participant is on the next domain, where no
/// world is), a first announcement that waits for sensing on the agent's topic (the order a busy host can give), and
/// commands beyond the robot's limits for five steps.
enum class Fault { None, UnmatchedCommandWriter, Hung, UnheardFirstParticipant, SensingFirst, OverLimit };

/// The agents of one process (one, or many with --ids) on one DDS participant. Each reads only its own admission
/// and sensing topics and runs its own controller; they share the participant, the announcement writer and the
/// command writer (both keyed by agent id), which is what makes a thousand agents in one process cheap.
class AgentHost {
 public:
  AgentHost(const std::vector<swirl::AgentParams>& agents, const swirl::Scenario& scenario,
            const swirl::wire::NodeOptions& node_options, bool quiet, Fault fault)
      : quiet_(quiet), fault_(fault), robots_(swirl::onRobotWire(scenario)), dt_(scenario.run.dt), queue_(agents.size()),
        node_options_(node_options) {
    announce_type_ = dds::TypeSupport(new swirl::wire::Guarded<swirl::msg::AnnouncementPubSubType>());
    admission_type_ = dds::TypeSupport(new swirl::wire::Guarded<swirl::msg::AdmissionPubSubType>());
    sensing_type_ = swirl::wire::sensingType(robots_);
    command_type_ = swirl::wire::commandType(robots_);
    for (std::size_t k = 0; k < agents.size(); ++k) {
      auto a = std::make_unique<HostedAgent>(agents[k], scenario.run.deadlock_window, queue_, k);
      if (a->params.purpose.kind == swirl::PurposeKind::Harmonic)
        a->planner = std::make_unique<swirl::HarmonicPlanner>(a->params, scenario.workspace_min,
                                                              scenario.workspace_max, scenario.dimension,
                                                              scenario.obstacles);
      agents_.push_back(std::move(a));
    }
    connect();
  }

  /// Runs until every hosted agent is done or a signal comes; returns the exit status.
  int run() {
    if (agents_.size() > 1) sayHost("hosting " + std::to_string(agents_.size()) + " agents; waiting for the world");
    else say(*agents_[0], "waiting for the world");
    std::size_t open = agents_.size();
    Clock::time_point next_sweep = Clock::now();
    while (!g_stop && open > 0) {
      const unsigned long seen = queue_.wakeup.count();
      for (std::size_t k : queue_.take()) service(*agents_[k], open);
      // Every 100 ms: announce the agents the world has not answered yet and notice a silent world. Admitted agents
      // are served only through the ready queue: every sample signals its agent's index.
      if (Clock::now() >= next_sweep) {
        bool world_remade = false;
        for (auto& a : agents_) {
          if (a->exit_code >= 0) continue;
          if (!a->admitted) service(*a, open);
          if (a->exit_code < 0) world_remade |= sweep(*a);
        }
        if (world_remade) remakeCommandWriter();
        noticeUnmatchedAnnouncements();
        next_sweep = Clock::now() + std::chrono::milliseconds(100);
      }
      queue_.wakeup.waitFor(seen, next_sweep);
    }
    return finish();
  }

 private:
  /// Makes the participant and every endpoint: the announcement and command writers, and each agent's admission
  /// and sensing readers. Called again, it first deletes the old participant with all of its endpoints.
  void connect() {
    retired_.clear();
    const bool first = !node_;
    node_.reset();
    swirl::wire::NodeOptions options = node_options_;
    if (first && fault_ == Fault::UnheardFirstParticipant) options.domain = (options.domain + 1) % 233;  // no world
    node_ = std::make_unique<swirl::wire::Node>(options);
    handshake_.made(Clock::now());
    announce_ = node_->writer(node_->topic(swirl::wire::kAnnounceTopic, announce_type_),
                              node_->stateWriterQos(swirl::wire::Durability::TransientLocal, 1));
    // The injected one-sided match: the first command writer is on a topic no world reads, so the world hears
    // nothing while this agent hears the world.
    command_ = node_->writer(node_->topic(fault_ == Fault::UnmatchedCommandWriter ? "swirl/fault/unmatched_commands"
                                                                                  : swirl::wire::commandTopic(robots_),
                                          command_type_),
                             node_->commandWriterQos());
    for (auto& a : agents_) {
      a->admission_reader = node_->reader(node_->topic(swirl::wire::admissionTopic(a->params.id), admission_type_),
                                          node_->stateReaderQos(swirl::wire::Durability::TransientLocal,
                                                                swirl::wire::kAdmissionDepth),
                                          &a->listener);
      a->sensing_reader = node_->reader(node_->topic(swirl::wire::sensingTopic(a->params.id, robots_), sensing_type_),
                                        node_->stepReaderQos(), &a->listener);
      a->sensing_writers_seen = 0;
      a->next_announce = Clock::now();
    }
  }

  void say(const HostedAgent& a, const std::string& what) const {
    if (!quiet_) std::printf("swirl_agent %d: %s\n", a.params.id, what.c_str());
    std::fflush(stdout);
  }
  void sayHost(const std::string& what) const {
    if (!quiet_) std::printf("swirl_agent %d-%d: %s\n", agents_.front()->params.id, agents_.back()->params.id, what.c_str());
    std::fflush(stdout);
  }

  void service(HostedAgent& a, std::size_t& open) {
    if (a.exit_code >= 0) return;
    readAdmission(a);
    if (a.exit_code < 0) readSensing(a);
    if (a.exit_code >= 0) --open;
  }

  /// Announces, notices a silent world, and returns true when the world has re-made this agent's sensing writer,
  /// which it does when it hears nothing from the agent (the one-sided match rule, world/world_node.cpp).
  bool sweep(HostedAgent& a) {
    const Clock::time_point now = Clock::now();
    dds::SubscriptionMatchedStatus matched;
    a.sensing_reader->get_subscription_matched_status(matched);
    const bool remade = a.admitted && a.sensing_writers_seen > 0 && matched.total_count > a.sensing_writers_seen;
    a.sensing_writers_seen = matched.total_count;
    const bool held = fault_ == Fault::SensingFirst && !a.admitted;
    if (!a.answered && !held && now >= a.next_announce) {
      swirl::msg::Announcement m = swirl::wire::toMessage(a.params, a.incarnation);
      announce_->write(&m);
      a.next_announce = now + std::chrono::milliseconds(500);
    }
    // A world that is gone (killed, restarting with --resume) sends nothing: the agent holds still (the world
    // moves it, so there is nothing to stop) and waits; it says so once.
    if (a.admitted && !a.waiting_for_world && now - a.last_sensing > std::chrono::seconds(2)) {
      a.waiting_for_world = true;
      say(a, "the world is silent (no sensing for 2 s): holding still until it is back");
    }
    return remade;
  }

  /// While an agent waits for its admission and no world has matched this process's announcements for a while:
  /// the world is not running, is on another domain, or (secure mode) the authentication handshake between the two
  /// participants never completed, which Fast DDS 2.9 does not retry. Seen with nine secure participants starting
  /// at once: one agent of eight stayed unmatched for good. So in secure mode the agent makes a new participant (a
  /// new handshake) on swirl::wire::HandshakeRetry's schedule; in plain mode it says so once.
  void noticeUnmatchedAnnouncements() {
    const Clock::time_point now = Clock::now();
    if (!handshake_.due(now)) return;
    if (std::all_of(agents_.begin(), agents_.end(), [](const auto& a) { return a->admitted || a->exit_code >= 0; }))
      return;
    dds::PublicationMatchedStatus matched;
    announce_->get_publication_matched_status(matched);
    if (matched.current_count > 0) return;
    const double waited = handshake_.waited(now);
    const bool secure = !node_options_.security_dir.empty();
    if (!secure && unmatched_said_) return;
    unmatched_said_ = true;
    const std::string what = "no world has matched our announcements for " + std::to_string(std::lround(waited)) +
                             " s (is it running, on this domain" + (secure ? ", with the same CA?); a new participant, "
                             "for a new authentication handshake" : "?); still announcing");
    if (agents_.size() == 1) say(*agents_[0], what);
    else sayHost(what);
    if (!secure) return;
    handshake_.failed();
    connect();
  }

  /// A new command writer: a new endpoint, which discovery matches afresh. The old one is kept, not deleted: the
  /// world takes a command writer that goes away for a process that died. At most once a second, so a host of
  /// many agents makes one for all of them.
  void remakeCommandWriter() {
    if (fault_ == Fault::Hung || Clock::now() < next_remake_) return;
    next_remake_ = Clock::now() + std::chrono::seconds(1);
    retired_.push_back(command_);
    command_ = node_->writer(node_->topic(swirl::wire::commandTopic(robots_), command_type_), node_->commandWriterQos());
    const std::string what = "the world does not hear us (it re-made a sensing writer): command writer re-made";
    if (agents_.size() == 1) say(*agents_[0], what);
    else sayHost(what);
  }

  void readAdmission(HostedAgent& a) {
    swirl::msg::Admission m;
    dds::SampleInfo info;
    while (a.exit_code < 0 && a.admission_reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || m.incarnation() != a.incarnation) continue;  // for another process with my id
      const std::string reason = m.reason().to_string();
      if (m.state() == swirl::msg::REJECTED) {
        std::fprintf(stderr, "swirl_agent %d: rejected by the world: %s\n", a.params.id, reason.c_str());
        a.exit_code = kRejected;
        a.answered = true;
      } else if (m.state() == swirl::msg::ADMITTED && !a.answered) {
        if ((reason == swirl::wire::kRobotWireAdmission) != robots_) {
          std::fprintf(stderr,
                       "swirl_agent %d: the world's scene %s robots or shapes and this agent's %s: start it with the "
                       "world's scenario (--scenario)\n",
                       a.params.id, robots_ ? "has no" : "has", robots_ ? "has" : "has none");
          a.exit_code = kRejected;
          a.answered = true;
          continue;
        }
        a.answered = true;
        if (!a.admitted) {
          a.admitted = true;
          a.last_sensing = Clock::now();
          say(a, "admitted");
        }
      } else if (m.state() == swirl::msg::RUN_FINISHED) {
        if (const auto status = swirl::statusNamed(reason);
            status == swirl::AgentStatus::Arrived || status == swirl::AgentStatus::Left) {
          say(a, "the run finished: " + reason);
          a.exit_code = kSuccess;
        } else {
          std::fprintf(stderr, "swirl_agent %d: the run finished and this agent is %s\n", a.params.id, reason.c_str());
          a.exit_code = kRunEndedFirst;
        }
      }
    }
  }

  /// Only the world writes my sensing topic, and only after it admitted an agent with my id: sensing that arrives
  /// before the admission (lost and not yet repaired on a lossy network) is taken as one. The agent still announces
  /// until the world answers (sweep): that sensing may be for another process with my id, which the world refuses
  /// this one against only once it hears the announcement.
  void readSensing(HostedAgent& a) {
    if (robots_) readSensingOf<swirl::msg::RobotSensingSample>(a);
    else readSensingOf<swirl::msg::SensingSample>(a);
  }

  template <class Sample>
  void readSensingOf(HostedAgent& a) {
    Sample m;
    dds::SampleInfo info;
    while (a.sensing_reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (!a.admitted) {
        a.admitted = true;
        say(a, "admitted (its sensing came before the admission)");
      }
      a.last_sensing = Clock::now();
      swirl::wire::SensingIn in;
      try {
        in = swirl::wire::fromMessage(m);
      } catch (const swirl::wire::InvalidSample& e) {
        std::fprintf(stderr, "swirl_agent %d: ignored a sensing sample: %s\n", a.params.id, e.what());
        continue;
      }
      if (a.waiting_for_world) {
        a.waiting_for_world = false;
        say(a, "the world is back (step " + std::to_string(in.step) + ")");
      }
      if (in.id != a.params.id) continue;
      // The EHPC: what the ring sees joins the map first, and a discovery re-plans (Q_i = 1).
      if (a.planner && a.planner->observe(in.position, in.sensing))
        say(a, "re-planned (" + std::to_string(a.planner->replans()) + ", " +
                   (a.planner->field().lastSolver() == swirl::HarmonicSolver::Multigrid ? "multigrid" : "direct") +
                   ") at step " + std::to_string(in.step));
      checkStep(in);
      swirl::Command c = swirl::commandFromSample(a.params, in.position, in.motion, in.time, in.sensing,
                                                  a.planner.get(), dt_, a.memory);
      if (a.planner) c.replans = a.planner->replans();
      if (fault_ == Fault::Hung && a.answers >= 20) continue;  // the injected hang: after 20 answers, no more
      // The injected broken limits: the answers to steps 20 to 24 add 10 to actuation.x (a unicycle's v [m/s], a
      // double integrator's a_x [m/s^2]).
      if (fault_ == Fault::OverLimit && in.step >= 20 && in.step < 25) c.actuation.x() += 10.0;
      writeCommand(a, in.step, c, swirl::wire::CommandKind::Move);
      ++a.answers;
    }
  }

  /// The command on the scene's wire: CommandSample, or RobotCommandSample in a scene with robots or shapes.
  void writeCommand(const HostedAgent& a, std::uint64_t step, const swirl::Command& c, swirl::wire::CommandKind kind) {
    if (robots_) {
      swirl::msg::RobotCommandSample out = swirl::wire::toRobotMessage(a.params.id, a.incarnation, step, c, kind);
      command_->write(&out);
    } else {
      swirl::msg::CommandSample out = swirl::wire::toMessage(a.params.id, a.incarnation, step, c, kind);
      command_->write(&out);
    }
  }

  /// The safety filter needs the world's step. It is the scenario's run.dt; the world's clock says so too
  /// (time = step dt), and where the two disagree (an agent started without the world's scenario) the world wins.
  void checkStep(const swirl::wire::SensingIn& in) {
    if (in.step == 0 || !(in.time > 0.0)) return;
    const double world_dt = in.time / static_cast<double>(in.step);
    if (std::abs(world_dt - dt_) <= 1e-9 * dt_) return;
    std::fprintf(stderr,
                 "swirl_agent: the world steps by %.9g s, not by run.dt = %.9g s: the safety filter uses %.9g s\n",
                 world_dt, dt_, world_dt);
    dt_ = world_dt;
  }

  /// Says goodbye for the agents still in the run (commands are best-effort: a few times), and combines the
  /// exit statuses: 3 if one was rejected, else 4 if one did not arrive, else 0.
  int finish() {
    std::vector<HostedAgent*> leaving;
    for (auto& a : agents_)
      if (a->exit_code < 0 && a->admitted) leaving.push_back(a.get());
    for (int round = 0; round < 5 && !leaving.empty(); ++round) {
      for (HostedAgent* a : leaving) writeCommand(*a, 0, swirl::Command{}, swirl::wire::CommandKind::Leave);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    int code = kSuccess, arrived = 0, rejected = 0, unfinished = 0;
    for (auto& a : agents_) {
      if (a->exit_code < 0) {
        a->exit_code = kSuccess;
        if (agents_.size() == 1) say(*a, "left");
      }
      rejected += a->exit_code == kRejected;
      unfinished += a->exit_code == kRunEndedFirst;
      arrived += a->exit_code == kSuccess;
    }
    if (rejected) code = kRejected;
    else if (unfinished) code = kRunEndedFirst;
    if (agents_.size() > 1)
      sayHost(std::to_string(arrived) + " arrived or left, " + std::to_string(unfinished) + " did not arrive, " +
              std::to_string(rejected) + " rejected");
    return code;
  }

  bool quiet_;
  Fault fault_;
  bool robots_;  ///< a scene with robots or shapes: sensing and commands on the robot wire (docs/interface.md)
  double dt_;  ///< the world's step [s], for the safety filter
  Clock::time_point next_remake_ = Clock::now();
  ReadyQueue queue_;
  swirl::wire::NodeOptions node_options_;
  swirl::wire::HandshakeRetry handshake_;  ///< when a participant that no world matched is made again
  bool unmatched_said_ = false;
  // The agents (and their listeners) outlive the node, whose destructor deletes the readers that call them.
  std::vector<std::unique_ptr<HostedAgent>> agents_;
  std::unique_ptr<swirl::wire::Node> node_;
  dds::TypeSupport announce_type_, admission_type_, sensing_type_, command_type_;
  dds::DataWriter* announce_ = nullptr;
  dds::DataWriter* command_ = nullptr;
  std::vector<dds::DataWriter*> retired_;  ///< command writers replaced by remakeCommandWriter()
};

/// The command line: the flags that describe agents go into `flags`, the rest into `run`.
struct RunFlags {
  std::string scenario_path, discovery_server, secure, fault;
  int domain = 0;
  int dimension = 2;
  double lease = 1.0;
  bool quiet = false;
};

void addFlags(CLI::App& app, swirl::AgentFlags& f, RunFlags& run) {
  app.add_option("--scenario,-s", run.scenario_path, "scenario file: this agent's parameters, or the defaults")
      ->check(CLI::ExistingFile);
  app.add_option("--id", f.id, "agent id (required unless --spec or --ids gives it)")->check(swirl::cli::nonNegative());
  app.add_option("--ids", f.ids,
                 "host mode: run these agents of the scenario in this one process, e.g. 0-999 or 0-9,20 (each has "
                 "its own controller and reads only its own sensing)");
  app.add_option("--spec", f.spec, "this agent as a YAML mapping of scenario agent keys, over the scenario's defaults");
  app.add_option("--domain,-d", run.domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("SWIRL_DOMAIN");
  app.add_option("--discovery-server", run.discovery_server,
                 "discover through the Fast DDS Discovery Server at IP:PORT[;IP:PORT...] (docs/deployment.md)")
      ->check(swirl::cli::fromCheck(swirl::wire::checkDiscoveryServer, "IP:PORT"));
  app.add_option("--liveliness", run.lease,
                 "the lease [s] of this participant (announced every quarter lease), which its command writer's "
                 "liveliness offers too; the world must use the same value")
      ->check(CLI::Range(0.05, 60.0));
  app.add_option("--dimension", run.dimension, "2 or 3, without a scenario")->check(CLI::IsMember({2, 3}));
  app.add_option("--start", f.start, "start, x,y[,z] [m] (required unless the scenario lists the id)");
  app.add_option("--goal", f.goal, "goal, x,y[,z] [m] (required unless the scenario lists the id)");
  app.add_option("--radius", f.radius, "rho [m]")->check(swirl::cli::positive());
  app.add_option("--delta", f.delta, "interaction shell width [m]")->check(swirl::cli::positive());
  app.add_option("--sensing-range", f.sensing_range, "ring width [m]")->check(swirl::cli::positive());
  app.add_option("--profile", f.profile, "weight profile")->check(CLI::IsMember({"linear", "sinusoidal", "exponential"}));
  app.add_option("--kg", f.kg, "attractor gain [1/s]")->check(swirl::cli::positive());
  app.add_option("--prf-max-speed", f.prf_max_speed, "attractor saturation [m/s]")->check(swirl::cli::positive());
  app.add_option("--velocity", f.velocity, "a constant purpose field instead of the attractor, x,y[,z] [m/s]");
  app.add_option("--kr", f.kr, "radial CRF gain")->check(swirl::cli::nonNegative());
  app.add_option("--kt", f.kt, "tangential CRF gain")->check(swirl::cli::nonNegative());
  app.add_option("--max-speed", f.max_speed, "speed limit on u [m/s]")->check(swirl::cli::positive());
  app.add_flag("--non-cooperative", f.non_cooperative, "ignore the CRF (a malfunctioning agent)");
  app.add_flag("--no-circulation", f.no_circulation, "no tangential CRF");
  app.add_flag("--quiet,-q", run.quiet, "print nothing but errors");
  app.add_option("--fault", run.fault,
                 "inject a fault: a first command writer no world hears, a hang after 20 answers, or a first "
                 "participant whose announcements no world hears, a first announcement held until sensing comes, or "
                 "commands beyond a robot's limits for five steps")
      ->check(CLI::IsMember({"unmatched-command-writer", "hung", "unheard-first-participant", "sensing-first",
                             "over-limit"}))
      ->group("Testing");
  app.add_option("--secure", run.secure, "DDS Security with the files of scripts/make-security in this folder")
      ->check(CLI::ExistingDirectory);
}

swirl::wire::NodeOptions nodeOptions(const RunFlags& run, const std::vector<swirl::AgentParams>& agents,
                                     const std::string& ids) {
  const int first = agents.front().id;
  swirl::wire::NodeOptions node;
  node.domain = run.domain;
  node.name = agents.size() == 1 ? "swirl_agent_" + std::to_string(first) : "swirl_agents_" + ids;
  node.liveliness_lease = run.lease;
  node.discovery_server = run.discovery_server;
  if (!run.secure.empty()) {  // my identity, and my own partition for what I write (docs/security.md)
    node.security_dir = run.secure;
    node.identity = swirl::wire::agentIdentity(first);
    node.publish_partition = swirl::wire::agentIdentity(first);
  }
  return node;
}

Fault faultNamed(const std::string& name) {
  if (name == "hung") return Fault::Hung;
  if (name == "unmatched-command-writer") return Fault::UnmatchedCommandWriter;
  if (name == "unheard-first-participant") return Fault::UnheardFirstParticipant;
  if (name == "sensing-first") return Fault::SensingFirst;
  if (name == "over-limit") return Fault::OverLimit;
  return Fault::None;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swirl_agent: agents of a distributed swirl run: one per process, or many with --ids"};
  swirl::AgentFlags flags;
  RunFlags run;
  addFlags(app, flags, run);
  std::vector<swirl::AgentParams> agents;
  swirl::Scenario scenario;  // without --scenario: the default workspace, no obstacles
  try {
    app.parse(argc, argv);
    if (!run.scenario_path.empty()) scenario = swirl::loadScenario(run.scenario_path);
    else scenario.dimension = run.dimension;
    flags.has_scenario = !run.scenario_path.empty();
    for (const char* other : {"--id", "--spec", "--start", "--goal", "--secure"})
      if (app.count(other)) flags.one_agent_flags.push_back(other);
    agents = swirl::agentsFromFlags(flags, scenario);
    if (run.fault == "over-limit" && !swirl::hasRobots(scenario))
      throw swirl::FlagError("--fault", "over-limit needs a scene with robots (a single integrator's command is u)");
    for (const swirl::AgentParams& a : agents)
      if (const std::string why = swirl::unknownToTheWorld(scenario, a); !why.empty())
        throw swirl::FlagError("--spec", "agent " + std::to_string(a.id) + ": " + why);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kSuccess : kBadInput;
  } catch (const swirl::FlagError& e) {
    std::cerr << "error: " << e.flag() << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const swirl::ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    AgentHost host(agents, scenario, nodeOptions(run, agents, flags.ids), run.quiet, faultNamed(run.fault));
    const int code = host.run();
    // Leave without tearing the participant down (see world/world_main.cpp): the world already knows, from our
    // leave or from the end of the run, and notices the rest through our lease.
    std::fflush(nullptr);
    std::_Exit(code);
  } catch (const std::exception& e) {
    std::cerr << "swirl_agent " << (agents.size() == 1 ? std::to_string(agents.front().id) : flags.ids)
              << ": error: " << e.what() << "\n";
    return kFailure;
  }
}
