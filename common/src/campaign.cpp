#include "swirl/campaign.hpp"

#include "swirl/scenario.hpp"
#include "swirl/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

namespace swirl {

namespace {

bool solvesAMap(const std::string& kind) { return kind == "corridor" || kind == "maze" || kind == "rooms"; }

/// Watches a run for the longest time each agent goes without progress (the world model's own measure).
class StallWatch : public StepObserver {
 public:
  void onStep(const WorldModel& world, const std::vector<Command>&) override {
    const auto& agents = world.agents();
    longest_.resize(agents.size(), 0.0);
    for (std::size_t s = 0; s < agents.size(); ++s)
      if (agents[s].status == AgentStatus::Active)
        longest_[s] = std::max(longest_[s], world.time() - agents[s].best_time);
  }
  void onEvents(const std::vector<Event>& events) override {
    for (const Event& e : events) {
      if (e.kind == EventKind::Deadlock) reason_[e.id] = e.detail;
    }
  }
  const std::vector<double>& longest() const { return longest_; }
  std::string reason(int id) const {
    const auto it = reason_.find(id);
    return it == reason_.end() ? std::string() : it->second;
  }

 private:
  std::vector<double> longest_;       ///< by slot [s]
  std::map<int, std::string> reason_;  ///< the last deadlock verdict of each id
};

struct Run {
  Scenario scenario;
  std::vector<ScheduledFault> faults;
};

Run prepare(const CampaignScene& scene) {
  Run r;
  r.scenario = parseScenario(generateScenario(scene.generator), "campaign scene " + std::to_string(scene.index));
  std::set<int> ids;  // the generators number their agents from 1; a fault on an id one did not make is dropped
  for (const AgentParams& a : r.scenario.agents) ids.insert(a.id);
  for (const auto& [kind, text] : scene.faults) {
    ScheduledFault f = parseFault(kind, text, r.scenario);
    if (ids.count(f.id)) r.faults.push_back(std::move(f));
  }
  checkFaults(r.faults, r.scenario);
  return r;
}

}  // namespace

CampaignScene drawScene(unsigned seed, int index, int max_agents, const std::vector<std::string>& models,
                        const std::vector<std::string>& shapes) {
  std::seed_seq mix{seed, static_cast<unsigned>(index), 0x5317u};
  std::mt19937 rng(mix);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  CampaignScene scene;
  scene.index = index;
  scene.seed = static_cast<unsigned>(rng());
  GeneratorOptions& g = scene.generator;
  const auto& kinds = generatorKinds();
  g.kind = kinds[rng() % kinds.size()];
  const int most = solvesAMap(g.kind) ? std::min(8, max_agents) : max_agents;
  g.agents = static_cast<int>(std::lround(std::exp(std::log(4.0) + unit(rng) * std::log(std::max(1.0, most / 4.0)))));
  g.agents = std::clamp(g.agents, 4, std::max(4, most));
  g.seed = scene.seed;
  g.radius = 0.3 + 0.7 * unit(rng);
  g.delta = 0.5 + unit(rng);
  g.dt = std::exp(std::log(0.01) + unit(rng) * std::log(25.0));
  g.name = "campaign-" + std::to_string(index);
  const int kills = std::min(g.agents - 1, static_cast<int>(rng() % 4));
  std::set<int> victims;
  while (static_cast<int>(victims.size()) < kills) victims.insert(1 + static_cast<int>(rng() % g.agents));
  char text[64];
  for (int v : victims) {
    std::snprintf(text, sizeof text, "%d@%.3f", v, 30.0 * unit(rng));
    scene.faults.emplace_back(FaultKind::Kill, text);
  }
  if (unit(rng) < 0.3) {
    std::snprintf(text, sizeof text, "%d@%.3f:%.3f", 1 + static_cast<int>(rng() % g.agents), 30.0 * unit(rng),
                  1.0 + 9.0 * unit(rng));
    scene.faults.emplace_back(FaultKind::Freeze, text);
  }
  // Drawn after the rest, so that every draw above is the same whatever the models.
  if (models.size() > 1 || (models.size() == 1 && models.front() != "single_integrator")) {
    g.model = models[rng() % models.size()];
    if (g.model != "single_integrator") g.max_acceleration = 0.5 + 2.5 * unit(rng);
    if (g.model == "unicycle") {
      g.max_turn_rate = 1.0 + 3.0 * unit(rng);
      g.max_angular_acceleration = 2.0 + 18.0 * unit(rng);
      g.reverse = rng() % 2 == 1;
    }
  }
  // Then the shape, drawn last: with the disc alone, the scene is the one --shapes disc gives.
  if (shapes.size() > 1 || (shapes.size() == 1 && shapes.front() != "disc")) {
    g.shape = shapes[rng() % shapes.size()];
    g.aspect = 0.3 + 0.6 * unit(rng);
  }
  return scene;
}

namespace {

void judge(const CampaignScene& scene, SceneOutcome& out) {
  const Run first = prepare(scene);
  std::set<int> killed;
  for (const ScheduledFault& f : first.faults)
    if (f.kind == FaultKind::Kill) killed.insert(f.id);

  Simulator sim(first.scenario);
  sim.schedule(first.faults);
  StallWatch watch;
  sim.run(&watch);
  const WorldModel& world = sim.world();
  out.steps = world.stepIndex();
  out.time = world.time();
  out.agent_overlap_pair_steps = world.overlaps();
  out.obstacle_overlap_agent_steps = world.obstacleOverlaps();
  out.min_separation = world.minSeparation();
  std::vector<const AgentRecord*> verdicts;
  for (std::size_t s = 0; s < world.agents().size(); ++s) {
    const AgentRecord& a = world.agents()[s];
    // A verdict the run itself disproved (the agent moved on, or arrived) is false too.
    out.false_deadlock_verdicts += a.withdrawn_verdicts > 0;
    if (a.status == AgentStatus::Rejected) continue;
    ++out.agents;
    if (killed.count(a.params.id) || a.status == AgentStatus::Failed || a.status == AgentStatus::Left) continue;
    ++out.survivors;
    if (a.status == AgentStatus::Arrived) {
      ++out.survivors_arrived;
      if (s < watch.longest().size()) out.longest_stall_s = std::max(out.longest_stall_s, watch.longest()[s]);
    } else if (a.status == AgentStatus::Deadlocked) {
      ++out.deadlock_verdicts;
      out.survivors_blocked += a.goal_covered;
      verdicts.push_back(&a);
    } else {
      ++out.survivors_unfinished;
    }
  }
  if (verdicts.empty()) return;

  // Each verdict is put to the test: the same scene, run on with the window ten times as long.
  Run longer = first;
  RunSettings& run = longer.scenario.run;
  run.deadlock_window *= 10.0;
  run.duration = std::max(run.duration, out.time + 3.0 * run.deadlock_window);  // time for the longer window
  Simulator again(longer.scenario);
  again.schedule(longer.faults);
  again.run(nullptr);
  for (const AgentRecord* held : verdicts) {
    const int id = held->params.id;
    bool freed = false;
    for (const AgentRecord& a : again.world().agents())
      freed = freed || (a.params.id == id && a.status == AgentStatus::Arrived);
    out.false_deadlock_verdicts += freed && held->withdrawn_verdicts == 0;
    out.verdicts.push_back(std::to_string(id) + ": " + watch.reason(id) +
                           (freed ? " (FALSE: it arrives when the run goes on)" : ""));
  }
}

}  // namespace

SceneOutcome runScene(const CampaignScene& scene) {
  SceneOutcome out;
  out.scene = scene;
  try {
    judge(scene, out);
  } catch (const std::exception& e) {
    out = SceneOutcome{};
    out.scene = scene;
    out.error = e.what();
  }
  return out;
}

}  // namespace swirl
