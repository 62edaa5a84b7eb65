// swirl_agent: one agent per process. It reads only its own sensing, computes u with the common/ controller,
// and publishes its command. It never reads anything about other agents beyond what the world senses for it.
//
// Exit status: 0 when it arrived or left; 2 for bad input; 3 when the world rejected it; 4 when the run ended
// with the agent not arrived; 1 for other failures.

#include "wire/adapter.hpp"
#include "wire/node.hpp"
#include "wire/type_support.hpp"

#include "swirl/controller.hpp"
#include "swirl/planner.hpp"
#include "swirl/scenario.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "cli_checks.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;
using swirl::Vec3;
namespace dds = swirl::wire::dds;

/// "x,y" or "x,y,z" into a vector of the scenario's dimension; throws CLI::ValidationError naming the flag.
Vec3 parseVector(const std::string& flag, const std::string& text, int dimension) {
  std::stringstream in(text);
  std::string part;
  std::vector<double> v;
  while (std::getline(in, part, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw CLI::ValidationError(flag, "'" + text + "' is not a list of numbers");
    }
    if (!std::isfinite(v.back())) throw CLI::ValidationError(flag, "'" + text + "' has a non-finite number");
  }
  if (static_cast<int>(v.size()) != dimension)
    throw CLI::ValidationError(flag, "'" + text + "' needs " + std::to_string(dimension) + " numbers");
  Vec3 out = Vec3::Zero();
  for (int i = 0; i < dimension; ++i) out[i] = v[i];
  return out;
}

swirl::wire::NodeOptions nodeOptions(int domain, int id, double lease, const std::string& secure) {
  swirl::wire::NodeOptions n{domain, "swirl_agent_" + std::to_string(id), lease};
  if (!secure.empty()) {  // my identity, and my own partition for what I write (docs/security.md)
    n.security_dir = secure;
    n.identity = swirl::wire::agentIdentity(id);
    n.publish_partition = swirl::wire::agentIdentity(id);
  }
  return n;
}

class Agent {
 public:
  Agent(const swirl::AgentParams& params, const swirl::Scenario& scenario, int domain, double lease, bool quiet,
        const std::string& secure)
      : params_(params),
        quiet_(quiet),
        incarnation_(std::random_device{}() * 4294967296ULL + std::random_device{}()),
        admission_listener_(wakeup_),
        sensing_listener_(wakeup_),
        node_(nodeOptions(domain, params.id, lease, secure)) {
    announce_type_ = dds::TypeSupport(new swirl::wire::Guarded<swirl::msg::AnnouncementPubSubType>());
    admission_type_ = dds::TypeSupport(new swirl::wire::Guarded<swirl::msg::AdmissionPubSubType>());
    sensing_type_ = dds::TypeSupport(new swirl::wire::Guarded<swirl::msg::SensingSamplePubSubType>());
    command_type_ = dds::TypeSupport(new swirl::wire::Guarded<swirl::msg::CommandSamplePubSubType>());
    announce_ = node_.writer(node_.topic(swirl::wire::kAnnounceTopic, announce_type_), node_.stateWriterQos(true, 1));
    admission_ = node_.reader(node_.topic(swirl::wire::admissionTopic(params.id), admission_type_),
                              node_.stateReaderQos(true, 1), &admission_listener_);
    sensing_ = node_.reader(node_.topic(swirl::wire::sensingTopic(params.id), sensing_type_), node_.stepReaderQos(),
                            &sensing_listener_);
    command_ = node_.writer(node_.topic(swirl::wire::kCommandTopic, command_type_), node_.commandWriterQos());
    if (params.purpose.kind == swirl::PurposeKind::Harmonic)
      planner_ = std::make_unique<swirl::HarmonicPlanner>(params, scenario.workspace_min, scenario.workspace_max,
                                                          scenario.dimension, scenario.obstacles);
  }

  int run() {
    say("waiting for the world");
    Clock::time_point next_announce = Clock::now();
    bool admitted = false;
    while (!g_stop) {
      const unsigned long seen = wakeup_.count();
      if (const int code = readAdmission(admitted); code >= 0) return code;
      if (!admitted && Clock::now() >= next_announce) {
        swirl::msg::Announcement m = swirl::wire::toMessage(params_, incarnation_);
        announce_->write(&m);
        next_announce = Clock::now() + std::chrono::milliseconds(500);
      }
      readSensing(admitted);
      // A world that is gone (killed, restarting with --resume) sends nothing: the agent holds still (the world
      // moves it, so there is nothing to stop) and waits; it says so once.
      if (admitted && !waiting_for_world_ && Clock::now() - last_sensing_ > std::chrono::seconds(2)) {
        waiting_for_world_ = true;
        say("the world is silent (no sensing for 2 s): holding still until it is back");
      }
      wakeup_.waitFor(seen, Clock::now() + std::chrono::milliseconds(100));
    }
    return leave(admitted);
  }

 private:
  void say(const std::string& what) const {
    if (!quiet_) std::printf("swirl_agent %d: %s\n", params_.id, what.c_str());
    std::fflush(stdout);
  }

  /// Returns an exit status when the agent is done, else -1.
  int readAdmission(bool& admitted) {
    swirl::msg::Admission m;
    dds::SampleInfo info;
    while (admission_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || m.incarnation() != incarnation_) continue;  // for another process with my id
      const std::string reason = m.reason().to_string();
      if (m.state() == swirl::msg::REJECTED) {
        std::fprintf(stderr, "swirl_agent %d: rejected by the world: %s\n", params_.id, reason.c_str());
        return 3;
      }
      if (m.state() == swirl::msg::ADMITTED && !admitted) {
        admitted = true;
        last_sensing_ = Clock::now();
        say("admitted");
      }
      if (m.state() == swirl::msg::RUN_FINISHED) {
        if (reason == "arrived" || reason == "left") {
          say("the run finished: " + reason);
          return 0;
        }
        std::fprintf(stderr, "swirl_agent %d: the run finished and this agent is %s\n", params_.id, reason.c_str());
        return 4;
      }
    }
    return -1;
  }

  /// Only the world writes my sensing topic, and only after it admitted me: sensing that arrives before the
  /// admission (lost and not yet repaired on a lossy network) is an admission too.
  void readSensing(bool& admitted) {
    swirl::msg::SensingSample m;
    dds::SampleInfo info;
    while (sensing_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (!admitted) {
        admitted = true;
        say("admitted (its sensing came before the admission)");
      }
      last_sensing_ = Clock::now();
      if (waiting_for_world_) {
        waiting_for_world_ = false;
        say("the world is back (step " + std::to_string(m.step()) + ")");
      }
      swirl::wire::SensingIn in;
      try {
        in = swirl::wire::fromMessage(m);
      } catch (const swirl::wire::InvalidSample& e) {
        std::fprintf(stderr, "swirl_agent %d: ignored a sensing sample: %s\n", params_.id, e.what());
        continue;
      }
      if (in.id != params_.id) continue;
      // The EHPC: what the ring sees joins the map first, and a discovery re-plans (Q_i = 1).
      if (planner_ && planner_->observe(in.position, in.sensing))
        say("re-planned (" + std::to_string(planner_->replans()) + ") at step " + std::to_string(in.step));
      swirl::Command c = swirl::computeCommand(params_, in.position, in.sensing, planner_.get());
      if (planner_) c.replans = planner_->replans();
      swirl::msg::CommandSample out = swirl::wire::toMessage(params_.id, incarnation_, in.step, c, false);
      command_->write(&out);
    }
  }

  int leave(bool admitted) {
    if (admitted) {
      // Commands are best-effort: say it a few times.
      swirl::msg::CommandSample out = swirl::wire::toMessage(params_.id, incarnation_, 0, swirl::Command{}, true);
      for (int k = 0; k < 5; ++k) {
        command_->write(&out);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    say("left");
    return 0;
  }

  swirl::AgentParams params_;
  bool quiet_;
  Clock::time_point last_sensing_ = Clock::now();
  bool waiting_for_world_ = false;
  std::uint64_t incarnation_;
  // The listeners outlive the node, whose destructor deletes the readers that call them.
  swirl::wire::Wakeup wakeup_;
  swirl::wire::SignallingListener admission_listener_;
  swirl::wire::SignallingListener sensing_listener_;
  swirl::wire::Node node_;
  dds::TypeSupport announce_type_, admission_type_, sensing_type_, command_type_;
  dds::DataWriter* announce_ = nullptr;
  dds::DataReader* admission_ = nullptr;
  dds::DataReader* sensing_ = nullptr;
  dds::DataWriter* command_ = nullptr;
  std::unique_ptr<swirl::HarmonicPlanner> planner_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swirl_agent: one agent of a distributed swirl run, in its own process"};
  std::string scenario_path, start, goal, profile, velocity, spec;
  int id = -1, domain = 0, dimension = 2;
  double lease = 1.0;
  std::optional<double> radius, delta, sensing_range, kg, prf_max_speed, kr, kt, max_speed;
  bool non_cooperative = false, no_circulation = false, quiet = false;
  app.add_option("--scenario,-s", scenario_path, "scenario file: this agent's parameters, or the defaults")
      ->check(CLI::ExistingFile);
  app.add_option("--id", id, "agent id (required unless --spec gives it)")->check(swirl::cli::nonNegative());
  app.add_option("--spec", spec, "this agent as a YAML mapping of scenario agent keys, over the scenario's defaults");
  app.add_option("--domain,-d", domain, "DDS domain id")->check(CLI::Range(0, 232))->envname("SWIRL_DOMAIN");
  app.add_option("--liveliness", lease, "liveliness lease of the command writer [s]")->check(CLI::Range(0.05, 60.0));
  app.add_option("--dimension", dimension, "2 or 3, without a scenario")->check(CLI::IsMember({2, 3}));
  app.add_option("--start", start, "start, x,y[,z] [m] (required unless the scenario lists the id)");
  app.add_option("--goal", goal, "goal, x,y[,z] [m] (required unless the scenario lists the id)");
  app.add_option("--radius", radius, "rho [m]")->check(swirl::cli::positive());
  app.add_option("--delta", delta, "interaction shell width [m]")->check(swirl::cli::positive());
  app.add_option("--sensing-range", sensing_range, "ring width [m]")->check(swirl::cli::positive());
  app.add_option("--profile", profile, "weight profile")->check(CLI::IsMember({"linear", "sinusoidal", "exponential"}));
  app.add_option("--kg", kg, "attractor gain [1/s]")->check(swirl::cli::positive());
  app.add_option("--prf-max-speed", prf_max_speed, "attractor saturation [m/s]")->check(swirl::cli::positive());
  app.add_option("--velocity", velocity, "a constant purpose field instead of the attractor, x,y[,z] [m/s]");
  app.add_option("--kr", kr, "radial CRF gain")->check(swirl::cli::nonNegative());
  app.add_option("--kt", kt, "tangential CRF gain")->check(swirl::cli::nonNegative());
  app.add_option("--max-speed", max_speed, "speed limit on u [m/s]")->check(swirl::cli::positive());
  app.add_flag("--non-cooperative", non_cooperative, "ignore the CRF (a malfunctioning agent)");
  app.add_flag("--no-circulation", no_circulation, "no tangential CRF");
  app.add_flag("--quiet,-q", quiet, "print nothing but errors");
  std::string secure;
  app.add_option("--secure", secure, "DDS Security with the files of scripts/make-security in this folder")
      ->check(CLI::ExistingDirectory);

  swirl::AgentParams p;
  swirl::Scenario scenario;  // without --scenario: the default workspace, no obstacles
  try {
    app.parse(argc, argv);
    bool listed = false;
    if (!scenario_path.empty()) {
      scenario = swirl::loadScenario(scenario_path);
      dimension = scenario.dimension;
      for (const auto& a : scenario.agents)
        if (a.id == id) {
          p = a;
          listed = true;
        }
    }
    if (!spec.empty()) {
      p = swirl::parseAgentSpec(scenario, spec, "--spec");
      if (id >= 0 && id != p.id) throw CLI::ValidationError("--id", "differs from the id in --spec");
      id = p.id;
      listed = true;
    }
    if (id < 0) throw CLI::ValidationError("--id", "is required");
    if (!listed && (start.empty() || goal.empty()))
      throw CLI::ValidationError("--start/--goal", "agent " + std::to_string(id) +
                                                       " is not in the scenario: give --start and --goal");
    if (!listed) p = swirl::agentFromDefaults(scenario, id, Vec3::Zero(), Vec3::Zero());
    if (!start.empty()) p.start = parseVector("--start", start, dimension);
    if (!goal.empty()) p.goal = parseVector("--goal", goal, dimension);
    if (radius) p.radius = *radius;
    if (delta) p.weight.delta = *delta;
    if (!profile.empty())
      p.weight.profile = profile == "linear"       ? swirl::WeightProfile::Linear
                         : profile == "sinusoidal" ? swirl::WeightProfile::Sinusoidal
                                                   : swirl::WeightProfile::Exponential;
    if (kg) p.purpose.kg = *kg;
    if (prf_max_speed) p.purpose.max_speed = *prf_max_speed;
    if (!velocity.empty()) {
      p.purpose.kind = swirl::PurposeKind::Constant;
      p.purpose.velocity = parseVector("--velocity", velocity, dimension);
      if (p.purpose.velocity.norm() == 0.0) throw CLI::ValidationError("--velocity", "must not be zero");
    }
    if (kr) p.crf.kr = *kr;
    if (kt) p.crf.kt = *kt;
    if (max_speed) p.max_speed = *max_speed;
    if (non_cooperative) p.cooperative = false;
    if (no_circulation) p.circulation = false;
    if (delta) p.sensing_range = *delta;  // the ring follows delta unless given
    if (sensing_range) p.sensing_range = *sensing_range;
    swirl::completeAgent(p, true, false);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const swirl::ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    Agent agent(p, scenario, domain, lease, quiet, secure);
    const int code = agent.run();
    // Leave without tearing the participant down (see world/world_main.cpp): the world already knows, from our
    // leave or from the end of the run, and notices the rest through our lease.
    std::fflush(nullptr);
    std::_Exit(code);
  } catch (const std::exception& e) {
    std::cerr << "swirl_agent " << id << ": error: " << e.what() << "\n";
    return 1;
  }
}
