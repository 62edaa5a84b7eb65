// swirl_campaign --scenes K --seed S --out DIR: runs K seeded scenes in-process, one per worker thread, and judges
// each on swirl's promises (docs/guarantees.md). Writes DIR/campaign.json (the totals and every scene) and
// DIR/campaign.csv (one row per scene), and prints the totals.
// Exit status: 0 when every promise held, 3 when one did not (an overlap or a false verdict), 2 for bad input.

#include "swirl/campaign.hpp"

#include "swirl/cli.hpp"

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

namespace {

struct Totals {
  int scenes = 0, errors = 0;
  long agent_overlaps = 0, obstacle_overlaps = 0;
  long survivors = 0, arrived = 0, blocked = 0, unfinished = 0, verdicts = 0, false_verdicts = 0;
  double longest_stall = 0.0, seconds = 0.0;

  void add(const swirl::SceneOutcome& o) {
    ++scenes;
    errors += !o.error.empty();
    agent_overlaps += o.agent_overlap_pair_steps;
    obstacle_overlaps += o.obstacle_overlap_agent_steps;
    survivors += o.survivors;
    arrived += o.survivors_arrived;
    blocked += o.survivors_blocked;
    unfinished += o.survivors_unfinished;
    verdicts += o.deadlock_verdicts;
    false_verdicts += o.false_deadlock_verdicts;
    longest_stall = std::max(longest_stall, o.longest_stall_s);
    seconds += o.seconds;
  }
  /// Survivors that arrived, among those for whom a way exists [-].
  double arrivalRate() const {
    return survivors - blocked > 0 ? static_cast<double>(arrived) / static_cast<double>(survivors - blocked) : 1.0;
  }
  bool held() const { return agent_overlaps == 0 && obstacle_overlaps == 0 && false_verdicts == 0 && errors == 0; }
};

nlohmann::json rowOf(const swirl::SceneOutcome& o) {
  const swirl::GeneratorOptions& g = o.scene.generator;
  nlohmann::json faults = nlohmann::json::array();
  for (const auto& [kind, text] : o.scene.faults) faults.push_back(std::string(swirl::flagOf(kind)) + " " + text);
  return {{"index", o.scene.index},     {"kind", g.kind},
          {"model", g.model},           {"shape", g.shape},
          {"agents_drawn", g.agents},   {"seed", g.seed},
          {"radius", g.radius},         {"delta", g.delta},
          {"dt", g.dt},                 {"faults", faults},
          {"error", o.error},           {"agents", o.agents},
          {"steps", o.steps},           {"time", o.time},
          {"agent_overlap_pair_steps", o.agent_overlap_pair_steps},
          {"obstacle_overlap_agent_steps", o.obstacle_overlap_agent_steps},
          {"survivors", o.survivors},   {"survivors_arrived", o.survivors_arrived},
          {"survivors_blocked", o.survivors_blocked},
          {"survivors_unfinished", o.survivors_unfinished},
          {"deadlock_verdicts", o.deadlock_verdicts},
          {"false_deadlock_verdicts", o.false_deadlock_verdicts},
          {"longest_stall_s", o.longest_stall_s}, {"verdicts", o.verdicts},
          {"seconds", o.seconds}};
}

void writeCsv(const std::string& path, const std::vector<swirl::SceneOutcome>& outcomes) {
  std::ofstream f(path);
  f << "index,kind,model,shape,agents_drawn,seed,radius,delta,dt,faults,error,agents,steps,time,agent_overlap_pair_steps,"
       "obstacle_overlap_agent_steps,survivors,survivors_arrived,survivors_blocked,survivors_unfinished,"
       "deadlock_verdicts,false_deadlock_verdicts,longest_stall_s,seconds\n";
  for (const swirl::SceneOutcome& o : outcomes) {
    const nlohmann::json r = rowOf(o);
    std::string faults, error = o.error;
    for (const auto& t : r["faults"]) faults += (faults.empty() ? "" : " ") + t.get<std::string>();
    for (char& c : error)
      if (c == '"' || c == '\n') c = '\'';
    f << o.scene.index << ',' << o.scene.generator.kind << ',' << o.scene.generator.model << ','
      << o.scene.generator.shape << ','
      << o.scene.generator.agents << ',' << o.scene.seed << ','
      << o.scene.generator.radius << ',' << o.scene.generator.delta << ',' << o.scene.generator.dt << ",\"" << faults
      << "\",\"" << error << "\"," << o.agents << ',' << o.steps << ',' << o.time << ',' << o.agent_overlap_pair_steps
      << ',' << o.obstacle_overlap_agent_steps << ',' << o.survivors << ',' << o.survivors_arrived << ','
      << o.survivors_blocked << ',' << o.survivors_unfinished << ',' << o.deadlock_verdicts << ','
      << o.false_deadlock_verdicts << ',' << o.longest_stall_s << ',' << o.seconds << '\n';
  }
}

/// What the command line asks for.
struct CampaignFlags {
  int scenes = 200, threads = 2, max_agents = 1000, first = 0;
  unsigned seed = 1;
  std::string out_dir;
  bool quiet = false;
  int export_index = -1;
  std::vector<std::string> models = swirl::motionModels();
  std::vector<std::string> shapes = swirl::bodyShapes();
};

/// Writes scene `index` as DIR/scene-INDEX.yaml and prints the swirl_sim command that runs it with its faults.
void exportScene(const CampaignFlags& f) {
  const swirl::CampaignScene scene = swirl::drawScene(f.seed, f.export_index, f.max_agents, f.models, f.shapes);
  const std::string path = f.out_dir + "/scene-" + std::to_string(f.export_index) + ".yaml";
  std::ofstream file(path);
  file << swirl::generateScenario(scene.generator);
  if (!file.flush()) throw std::runtime_error(path + ": cannot be written");
  std::string command = "swirl_sim " + path + " --out " + f.out_dir + "/run-" + std::to_string(f.export_index);
  for (const auto& [kind, text] : scene.faults) command += " " + std::string(swirl::flagOf(kind)) + " " + text;
  std::printf("%s\n", command.c_str());
}

/// Runs the scenes on f.threads workers, one scene each at a time; the outcomes are in scene order, whatever the
/// threads. On a terminal, a progress bar.
std::vector<swirl::SceneOutcome> runScenes(const CampaignFlags& f) {
  std::vector<swirl::SceneOutcome> outcomes(static_cast<std::size_t>(f.scenes));
  std::atomic<int> next{0}, done{0};
  std::mutex shown;
  const bool bar = !f.quiet && isatty(STDERR_FILENO);
  const auto worker = [&] {
    for (int k; (k = next++) < f.scenes;) {
      const auto began = std::chrono::steady_clock::now();
      swirl::SceneOutcome o = swirl::runScene(swirl::drawScene(f.seed, f.first + k, f.max_agents, f.models, f.shapes));
      o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
      outcomes[static_cast<std::size_t>(k)] = std::move(o);
      const int finished = ++done;
      if (bar) {
        const std::lock_guard<std::mutex> lock(shown);
        const int width = 40, filled = finished * width / f.scenes;
        std::fprintf(stderr, "\rswirl_campaign: [%s%s] %d/%d scenes", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), finished, f.scenes);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < f.threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (bar) std::fprintf(stderr, "\n");
  return outcomes;
}

/// Totals by a scene's motion model and by its body shape.
struct Breakdown {
  std::map<std::string, Totals> by_model, by_shape;
};

/// The totals as campaign.json names them, for the whole campaign, for each model and for each shape.
nlohmann::json totalsOf(const Totals& t) {
  return {{"scenes", t.scenes},
          {"scene_errors", t.errors},
          {"agent_overlap_pair_steps", t.agent_overlaps},
          {"obstacle_overlap_agent_steps", t.obstacle_overlaps},
          {"survivors", t.survivors},
          {"survivors_arrived", t.arrived},
          {"survivors_blocked", t.blocked},
          {"survivors_unfinished", t.unfinished},
          {"survivor_arrival_rate_where_a_way_exists", t.arrivalRate()},
          {"deadlock_verdicts", t.verdicts},
          {"false_deadlock_verdicts", t.false_verdicts},
          {"longest_stall_s", t.longest_stall},
          {"scene_seconds", t.seconds}};
}

nlohmann::json summaryOf(const CampaignFlags& f, const Totals& totals, const Breakdown& parts, nlohmann::json rows) {
  nlohmann::json summary = totalsOf(totals);
  summary["seed"] = f.seed;
  summary["first"] = f.first;
  summary["max_agents"] = f.max_agents;
  summary["models"] = f.models;
  summary["shapes"] = f.shapes;
  summary["by_model"] = nlohmann::json::object();
  for (const auto& [model, t] : parts.by_model) summary["by_model"][model] = totalsOf(t);
  summary["by_shape"] = nlohmann::json::object();
  for (const auto& [shape, t] : parts.by_shape) summary["by_shape"][shape] = totalsOf(t);
  summary["rows"] = std::move(rows);
  return summary;
}

void printTotals(const CampaignFlags& f, const Totals& totals, const Breakdown& parts) {
  std::printf("swirl_campaign: %d scenes (seed %u, N up to %d), %.0f scene-seconds\n", totals.scenes, f.seed,
              f.max_agents, totals.seconds);
  std::printf("  overlaps            %ld agent pair-steps, %ld obstacle agent-steps\n", totals.agent_overlaps,
              totals.obstacle_overlaps);
  std::printf("  survivors           %ld: %ld arrived, %ld blocked (no way exists), %ld unfinished\n",
              totals.survivors, totals.arrived, totals.blocked, totals.unfinished);
  std::printf("  arrival rate        %.2f %% of the survivors for whom a way exists\n", 100.0 * totals.arrivalRate());
  std::printf("  deadlock verdicts   %ld, false %ld (freed when run on with a tenfold window)\n", totals.verdicts,
              totals.false_verdicts);
  std::printf("  longest stall       %.1f s before an arrival\n", totals.longest_stall);
  for (const auto* part : {&parts.by_model, &parts.by_shape})
    if (part->size() > 1)
      for (const auto& [name, t] : *part)
        std::printf("  %-19s %d scenes, %ld overlaps, %.2f %% of %ld survivors arrived, %ld false verdicts\n",
                    name.c_str(), t.scenes, t.agent_overlaps + t.obstacle_overlaps, 100.0 * t.arrivalRate(),
                    t.survivors - t.blocked, t.false_verdicts);
  if (totals.errors) std::printf("  scene errors        %d (see campaign.csv)\n", totals.errors);
  std::printf("wrote %s/campaign.json and campaign.csv\n", f.out_dir.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swirl_campaign: run many seeded scenes in-process and judge swirl's promises on them"};
  CampaignFlags f;
  app.add_option("--scenes,-k", f.scenes, "how many scenes")->check(CLI::Range(1, 10000000));
  app.add_option("--seed,-s", f.seed, "the campaign's seed: the same seed gives the same scenes");
  app.add_option("--first", f.first, "the index of the first scene (to run a campaign in parts)")
      ->check(CLI::Range(0, 1000000000));
  app.add_option("--max-agents", f.max_agents, "the largest N drawn (default 1,000)")->check(CLI::Range(4, 100000));
  app.add_option("--threads,-j", f.threads, "worker threads, one scene each at a time (default 2)")
      ->check(CLI::Range(1, 256));
  app.add_option("--out,-o", f.out_dir, "directory for campaign.json and campaign.csv")->required();
  app.add_flag("--quiet,-q", f.quiet, "print nothing but errors");
  app.add_option("--models", f.models,
                 "the motion models drawn, one per scene (default all: single_integrator, unicycle, "
                 "double_integrator)")
      ->delimiter(',')
      ->check(CLI::IsMember(swirl::motionModels()));
  app.add_option("--shapes", f.shapes,
                 "the body shapes drawn, one per scene (default all: disc, capsule, box)")
      ->delimiter(',')
      ->check(CLI::IsMember(swirl::bodyShapes()));
  app.add_option("--export", f.export_index,
                 "write scene INDEX of the campaign as DIR/scene-INDEX.yaml, print the swirl_sim command that runs it "
                 "with its faults, and run nothing")
      ->check(CLI::Range(0, 1000000000));
  if (const auto stop = swirl::cli::parse(app, argc, argv)) return *stop;

  return swirl::cli::exitStatusOf([&] {
    std::error_code ec;
    std::filesystem::create_directories(f.out_dir, ec);
    if (ec) throw std::runtime_error(f.out_dir + ": cannot be created: " + ec.message());
    if (f.export_index >= 0) {
      exportScene(f);
      return 0;
    }
    const std::vector<swirl::SceneOutcome> outcomes = runScenes(f);
    Totals totals;
    Breakdown parts;
    nlohmann::json rows = nlohmann::json::array();
    for (const swirl::SceneOutcome& o : outcomes) {
      totals.add(o);
      parts.by_model[o.scene.generator.model].add(o);
      parts.by_shape[o.scene.generator.shape].add(o);
      rows.push_back(rowOf(o));
    }
    std::ofstream(f.out_dir + "/campaign.json") << summaryOf(f, totals, parts, std::move(rows)).dump(1) << "\n";
    writeCsv(f.out_dir + "/campaign.csv", outcomes);
    if (!f.quiet) printTotals(f, totals, parts);
    return totals.held() ? 0 : 3;
  });
}
