// swirl_bench_world: one world step in-process (sense every ring, integrate, check contacts) at 1k to 20k agents,
// with the world's FCL broadphase, the pure uniform grid, and a naive O(N^2) loop as the baseline, all in the
// same run; then the controller's cost per agent. Google Benchmark does the timing; the summary prints medians,
// ratios to the naive loop and the log-log slope of each engine.
//   swirl_bench_world [--quick] [Google Benchmark flags]    --quick: 1k to 5k only

#include "swirl/proximity.hpp"

#include "swirl/controller.hpp"
#include "swirl/world_model.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using swirl::Vec3;

/// The baseline: every pair and every obstacle is a candidate (what a step costs without a broadphase).
class NaiveProximity : public swirl::ProximityEngine {
 public:
  explicit NaiveProximity(std::size_t obstacles) : obstacles_(obstacles) {}
  void query(const std::vector<swirl::Body>& bodies, swirl::ProximityAnswer& out) override {
    out.pairs.clear();
    for (std::size_t i = 0; i < bodies.size(); ++i)
      for (std::size_t j = i + 1; j < bodies.size(); ++j) {
        const double reach = bodies[i].radius + bodies[i].sensing_range + bodies[j].radius + bodies[j].sensing_range;
        if ((bodies[i].position - bodies[j].position).squaredNorm() < reach * reach)
          out.pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
    std::vector<int> all(obstacles_);
    for (std::size_t k = 0; k < obstacles_; ++k) all[k] = static_cast<int>(k);
    out.obstacles.assign(bodies.size(), all);
  }

 private:
  std::size_t obstacles_;
};

constexpr double kRadius = 0.5, kRange = 0.8;  // rho and the ring width [m]: a neighbour within 1.8 m is seen

/// circle: N discs 2.6 m apart on a circle, bound for the antipodes (the start of RVO2's benchmark).
/// swap: N discs at random in a square, about 2.4 neighbours in each ring, with sqrt(N) boxes; pairs trade
/// places.
/// `variant` > 0 gives another scene of the same kind and size: the circle turned by a random angle, the swap
/// drawn from another seed.
swirl::Scenario scene(const std::string& kind, int n, int variant = 0) {
  swirl::Scenario s;
  s.name = kind;
  s.run.dt = 0.01;
  std::mt19937 rng(7 + variant);
  const double turn = variant == 0 ? 0.0 : std::uniform_real_distribution<double>(0.0, 2.0 * M_PI)(rng);
  std::vector<Vec3> starts;
  if (kind == "circle") {
    const double r = n * 2.6 / (2.0 * M_PI);
    s.workspace_min = Vec3(-r - 5, -r - 5, -1);
    s.workspace_max = Vec3(r + 5, r + 5, 1);
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n + turn;
      starts.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
    }
  } else {
    const double seen_area = M_PI * std::pow(2 * kRadius + kRange, 2);  // where a neighbour is in the ring [m^2]
    const double side = std::sqrt(n * seen_area / 2.4);
    s.workspace_min = Vec3(0, 0, -1);
    s.workspace_max = Vec3(side, side, 1);
    std::uniform_real_distribution<double> at(1.0, side - 1.0);
    const int boxes = static_cast<int>(std::sqrt(n));
    for (int k = 0; k < boxes; ++k) {
      const Vec3 c(at(rng), at(rng), 0.0);
      s.obstacles.push_back(swirl::Box{c - Vec3(0.5, 0.5, 1), c + Vec3(0.5, 0.5, 1)});
    }
    // Rejection sampling on a grid of 1 m cells: starts at least 2 rho apart and clear of the boxes.
    std::map<std::pair<int, int>, std::vector<Vec3>> cells;
    while (static_cast<int>(starts.size()) < n) {
      const Vec3 p(at(rng), at(rng), 0.0);
      bool free = true;
      for (const auto& o : s.obstacles) {
        const auto& b = std::get<swirl::Box>(o);
        free &= p.x() < b.min.x() - kRadius || p.x() > b.max.x() + kRadius || p.y() < b.min.y() - kRadius ||
                p.y() > b.max.y() + kRadius;
        if (!free) break;
      }
      const int cx = static_cast<int>(p.x()), cy = static_cast<int>(p.y());
      for (int dx = -1; dx <= 1 && free; ++dx)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (const Vec3& q : cells[{cx + dx, cy + dy}]) free &= (q - p).norm() >= 2 * kRadius;
      if (!free) continue;
      cells[{cx, cy}].push_back(p);
      starts.push_back(p);
    }
  }
  for (int i = 0; i < n; ++i) {
    swirl::AgentParams a = swirl::defaultAgentParams();
    a.id = i;
    a.radius = kRadius;
    a.sensing_range = kRange;
    a.start = starts[i];
    a.goal = kind == "circle" ? Vec3(-starts[i]) : starts[(i ^ 1) < n ? (i ^ 1) : i];
    a.target_radius = kRadius + kRange;
    s.agents.push_back(a);
  }
  return s;
}

enum Engine { kFcl, kGrid, kNaive };
const char* const kEngineNames[] = {"fcl", "grid", "naive"};

/// `scenes` > 1 steps that many worlds of the same kind and size in turn (see pairSearch).
void worldStep(benchmark::State& state, const std::string& kind, Engine engine, int scenes = 1) {
  const int n = static_cast<int>(state.range(0));
  struct One {
    swirl::Scenario scenario;
    std::unique_ptr<swirl::FclProximity> fcl;
    std::unique_ptr<NaiveProximity> naive;
    std::unique_ptr<swirl::WorldModel> world;
  };
  std::vector<std::unique_ptr<One>> worlds;
  for (int v = 0; v < scenes; ++v) {
    auto w = std::make_unique<One>();
    w->scenario = scene(kind, n, v);
    w->fcl = std::make_unique<swirl::FclProximity>(w->scenario.obstacles);
    w->naive = std::make_unique<NaiveProximity>(w->scenario.obstacles.size());
    w->world = std::make_unique<swirl::WorldModel>(
        w->scenario, engine == kFcl ? static_cast<swirl::ProximityEngine*>(w->fcl.get())
                     : engine == kNaive ? static_cast<swirl::ProximityEngine*>(w->naive.get())
                                        : nullptr);
    for (const auto& a : w->scenario.agents) w->world->addAgent(a, nullptr, swirl::Admissions::Batched);
    w->world->updateAdmissions();
    worlds.push_back(std::move(w));
  }
  // A small velocity that flips sign every step: the bodies move (the tree is refitted) but stay in place.
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.1);
  std::vector<Vec3> velocity(n);
  for (auto& v : velocity) v = Vec3(g(rng), g(rng), 0.0);
  std::vector<swirl::Sensing> sensing;
  long neighbours = 0, steps = 0;
  int turn = 0;
  for (auto _ : state) {
    swirl::WorldModel& world = *worlds[turn]->world;
    world.senseAll(sensing);
    world.step(velocity, worlds[turn]->scenario.run.dt);
    if (++turn == scenes) {  // every world has made this step: flip for the next round
      turn = 0;
      for (auto& v : velocity) v = -v;
    }
    world.takeEvents();
    for (const auto& x : sensing) neighbours += static_cast<long>(x.neighbours.size());
    ++steps;
  }
  state.counters["neighbours"] = static_cast<double>(neighbours) / (static_cast<double>(steps) * n);
}

/// The pair search alone (PairFinder), on the bodies of the same scenes: most of a step at 1k. With `scenes` > 1
/// it takes `scenes` different scenes in turn: a scene replayed call after call lets the branch predictor learn
/// a small scene's whole pattern (docs/performance.md), which no moving run repeats.
void pairSearch(benchmark::State& state, const std::string& kind, int scenes) {
  const int n = static_cast<int>(state.range(0));
  std::vector<std::vector<swirl::Body>> bodies(scenes);
  for (int v = 0; v < scenes; ++v)
    for (const auto& a : scene(kind, n, v).agents) bodies[v].push_back({a.start, a.radius, a.sensing_range});
  swirl::PairFinder finder;
  std::vector<std::pair<int, int>> pairs;
  int turn = 0;
  for (auto _ : state) {
    finder.find(bodies[turn], pairs);
    turn = (turn + 1) % scenes;
  }
  state.counters["pairs_per_body"] = static_cast<double>(pairs.size()) / n;
}

/// One agent's computeCommand with a typical ring: three neighbours and one boundary point.
void controller(benchmark::State& state) {
  swirl::AgentParams p = swirl::defaultAgentParams();
  p.radius = kRadius;
  p.sensing_range = kRange;
  p.goal = Vec3(10, 0, 0);
  swirl::Sensing in;
  in.neighbours = {{Vec3(1.3, 0.2, 0), kRadius}, {Vec3(-0.4, 1.2, 0), kRadius}, {Vec3(0.1, -1.5, 0), kRadius}};
  in.boundary = {{Vec3(0, 0.9, 0), Vec3(0, -1, 0)}};
  const Vec3 x(0, 0, 0);
  for (auto _ : state) benchmark::DoNotOptimize(swirl::computeCommand(p, x, in, nullptr));
}

/// Keeps the median of each benchmark for the summary.
class Summary : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median")
        median_ms[r.run_name.function_name + "/" + r.run_name.args] = r.GetAdjustedRealTime() * 1e3 /
            benchmark::GetTimeUnitMultiplier(r.time_unit);
  }
  std::map<std::string, double> median_ms;
};

double slope(const std::vector<std::pair<double, double>>& xy) {  // least squares of log y on log x
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (auto [x, y] : xy) {
    sx += std::log(x), sy += std::log(y), sxx += std::log(x) * std::log(x), sxy += std::log(x) * std::log(y);
  }
  const double k = static_cast<double>(xy.size());
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::vector<char*> args{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    else args.push_back(argv[i]);
  }
  std::string reps = "--benchmark_repetitions=5";
  std::string only = "--benchmark_report_aggregates_only=true";
  args.insert(args.begin() + 1, {reps.data(), only.data()});
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());

  const std::vector<int> sizes = quick ? std::vector<int>{1000, 2000, 5000}
                                       : std::vector<int>{1000, 2000, 5000, 10000, 20000};
  for (const std::string kind : {"circle", "swap"})
    for (Engine e : {kFcl, kGrid, kNaive}) {
      auto* b = benchmark::RegisterBenchmark(("world_step/" + kind + "/" + kEngineNames[e]).c_str(),
                                             [kind, e](benchmark::State& st) { worldStep(st, kind, e); });
      for (int n : sizes) b->Arg(n);
      b->Unit(benchmark::kMillisecond)->UseRealTime();
    }
  for (const std::string kind : {"circle", "swap"}) {
    auto* b = benchmark::RegisterBenchmark(("world_step_4_scenes/" + kind + "/fcl").c_str(),
                                           [kind](benchmark::State& st) { worldStep(st, kind, kFcl, 4); });
    for (int n : sizes) b->Arg(n);
    b->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  for (const std::string kind : {"circle", "swap"})
    for (int scenes : {1, 16}) {
      auto* b = benchmark::RegisterBenchmark(("pair_search/" + kind + "/" + std::to_string(scenes)).c_str(),
                                             [kind, scenes](benchmark::State& st) { pairSearch(st, kind, scenes); });
      for (int n : sizes) b->Arg(n);
      b->Unit(benchmark::kMicrosecond)->UseRealTime();
    }
  benchmark::RegisterBenchmark("controller", controller)->Unit(benchmark::kNanosecond);

  Summary summary;
  benchmark::RunSpecifiedBenchmarks(&summary);
  benchmark::Shutdown();

  std::printf("\nworld step, median of 5 [ms]; ratio = naive / engine\n");
  for (const std::string kind : {"circle", "swap"}) {
    std::printf("%-7s %7s %9s %9s %9s %11s %11s\n", kind.c_str(), "N", "fcl", "grid", "naive", "naive/fcl",
                "naive/grid");
    std::map<Engine, std::vector<std::pair<double, double>>> fit;
    for (int n : sizes) {
      double ms[3];
      for (Engine e : {kFcl, kGrid, kNaive}) {
        const auto it = summary.median_ms.find("world_step/" + kind + "/" + kEngineNames[e] + "/" + std::to_string(n));
        ms[e] = it == summary.median_ms.end() ? NAN : it->second;
        if (std::isfinite(ms[e])) fit[e].push_back({static_cast<double>(n), ms[e]});
      }
      std::printf("%-7s %7d %9.3f %9.3f %9.2f %11.1f %11.1f\n", "", n, ms[kFcl], ms[kGrid], ms[kNaive],
                  ms[kNaive] / ms[kFcl], ms[kNaive] / ms[kGrid]);
    }
    std::printf("%-7s %7s %9.2f %9.2f %9.2f   (log-log slope)\n", "", "slope", slope(fit[kFcl]), slope(fit[kGrid]),
                slope(fit[kNaive]));
  }
  // One row of medians over the sizes, with its log-log slope; `per_body` prints ns per body instead of ms.
  const auto row = [&](const std::string& label, const std::string& prefix, bool per_body) {
    std::printf("\n%-16s", label.c_str());
    std::vector<std::pair<double, double>> fit;
    for (int n : sizes) {
      const auto it = summary.median_ms.find(prefix + std::to_string(n));
      const double ms = it == summary.median_ms.end() ? NAN : it->second;
      if (std::isfinite(ms)) fit.push_back({static_cast<double>(n), ms});
      if (per_body) std::printf(" %8.1f", ms * 1e6 / n);
      else std::printf(" %8.3f", ms);
    }
    std::printf(" %8.2f", slope(fit));
  };
  const auto header = [&](const char* title) {
    std::printf("\n%s\n%-16s", title, "N");
    for (int n : sizes) std::printf(" %8d", n);
    std::printf("    slope");
  };
  header("world step (fcl), median of 5 [ms]: one world replayed, or 4 worlds of the same size in turn");
  for (const std::string kind : {"circle", "swap"}) {
    row(kind + "  1 world", "world_step/" + kind + "/fcl/", false);
    row(kind + "  4 worlds", "world_step_4_scenes/" + kind + "/fcl/", false);
  }
  std::printf("\n");
  header("pair search alone, median of 5 [ns per body]; one scene replayed, or 16 in turn");
  for (const std::string kind : {"circle", "swap"})
    for (int scenes : {1, 16})
      row(kind + " " + std::to_string(scenes) + (scenes > 1 ? " scenes" : " scene"),
          "pair_search/" + kind + "/" + std::to_string(scenes) + "/", true);
  std::printf("\n");
  if (auto it = summary.median_ms.find("controller/"); it != summary.median_ms.end())
    std::printf("controller: %.0f ns per agent per step (median of 5)\n", it->second * 1e6);
  return 0;
}
