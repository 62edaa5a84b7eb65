// swirl_bench_harmonic: the harmonic purpose field's solver (sparse LDL' on u = 1 - V over the free cells, in
// slice-dissection order; a re-solve recomputes only the changed columns of the factor) against a red-black SOR with
// the optimal omega, run in the same process on the same maps. Both are scored by the no-trap
// test: from every free cell joined to the goal, some neighbour must have a strictly larger u.
//   swirl_bench_harmonic [--full]     --full adds 1024^2, 40^3, 128^3 and the slow SOR runs (several minutes)

#include "swirl/harmonic.hpp"

#include <iostream>  // Eigen's MetisSupport uses std::cerr without including it
#include <Eigen/MetisSupport>
#include <Eigen/SparseCholesky>
#include <sys/mman.h>
#include <unistd.h>
#include <xmmintrin.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

/// Rooms with doors over an n^2 (or n^3) grid: walls every `room` cells, a door in each wall. room = 0: no walls
/// (the unknown-map mode's first solve).
std::vector<std::uint8_t> roomsMap(int n, int nz, int room) {
  std::vector<std::uint8_t> wall(static_cast<std::size_t>(n) * n * nz, 0);
  if (room == 0) return wall;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const bool on = (x % room == 0) || (y % room == 0);
        const bool door = (x % room == 0 && (y % room) > room / 2 - 3 && (y % room) < room / 2 + 3) ||
                          (y % room == 0 && (x % room) > room / 2 - 3 && (x % room) < room / 2 + 3);
        wall[(static_cast<std::size_t>(z) * n + y) * n + x] = on && !door;
      }
  return wall;
}

/// A maze over an n^2 grid: `m` by `m` square cells (walls one grid cell thick, corridors about (n - 1) / m - 1
/// wide) carved by a depth-first search from a fixed seed, so every run sees the same maze.
std::vector<std::uint8_t> mazeMap(int n, int m) {
  std::vector<std::uint8_t> wall(static_cast<std::size_t>(n) * n, 1);
  const auto edge = [&](int i) { return i * (n - 1) / m; };  // the wall line before maze cell i
  const auto open = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) wall[static_cast<std::size_t>(y) * n + x] = 0;
  };
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(m) * m, 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  std::mt19937 random(1);
  while (!stack.empty()) {
    const int c = stack.back(), cx = c % m, cy = c / m;
    open(edge(cx) + 1, edge(cy) + 1, edge(cx + 1), edge(cy + 1));
    int next[4], count = 0;
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& s : d) {
      const int ax = cx + s[0], ay = cy + s[1];
      if (ax >= 0 && ay >= 0 && ax < m && ay < m && !seen[ay * m + ax]) next[count++] = ay * m + ax;
    }
    if (count == 0) {
      stack.pop_back();
      continue;
    }
    const int to = next[std::uniform_int_distribution<int>(0, count - 1)(random)], tx = to % m, ty = to / m;
    // The wall between the two cells, opened along the whole side.
    if (tx != cx) {
      const int x = edge(std::max(cx, tx));
      open(x, edge(cy) + 1, x + 1, edge(cy + 1));
    } else {
      const int y = edge(std::max(cy, ty));
      open(edge(cx) + 1, y, edge(cx + 1), y + 1);
    }
    seen[to] = 1;
    stack.push_back(to);
  }
  return wall;
}

struct Result {
  double seconds;  ///< the solve and a read of the whole field
  long trapped;
  double smallest;
  swirl::HarmonicSolver used = swirl::HarmonicSolver::Direct;
  int peels = 0;
  double to_direction = 0.0;  ///< the solve and one direction(), what an agent waits for
};

/// The times of a re-solve after a small discovery.
struct ReSolve {
  double to_direction = 0.0;  ///< the re-solve and the direction beside the discovery, what its agent waits for
  double whole = 0.0;         ///< the re-solve and a read of the whole field
};

long countTraps(const std::vector<double>& u, const std::vector<std::uint8_t>& wall, int n, int nz, std::size_t goal,
                double* smallest) {
  long trapped = 0;
  *smallest = 1.0;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::size_t k = (static_cast<std::size_t>(z) * n + y) * n + x;
        if (wall[k] || k == goal) continue;
        const double here = u[k];
        if (here > 0.0) *smallest = std::min(*smallest, here);
        bool up = false;
        const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& s : d) {
          const int a = x + s[0], b = y + s[1], c = z + s[2];
          if (a < 0 || b < 0 || c < 0 || a >= n || b >= n || c >= nz) continue;
          if (u[(static_cast<std::size_t>(c) * n + b) * n + a] > here) up = true;
        }
        trapped += !up || here <= 0.0;
      }
  return trapped;
}

/// A full solve and a re-solve after five new boundary cells, by `solver`. A direct solve's field is
/// back-substituted as it is read, so each is timed twice: to the first direction(), and to the whole field.
Result harmonic(const std::vector<std::uint8_t>& wall, int n, int nz, swirl::HarmonicSolver solver, ReSolve* resolve,
                std::size_t* bytes) {
  swirl::GridSpec g;
  g.nx = g.ny = n;
  g.nz = nz;
  g.cell = 1.0;
  g.origin = swirl::Vec3(0, 0, nz == 1 ? -0.5 : 0.0);
  const swirl::Vec3 goal(n - 1.5, n - 1.5, nz == 1 ? 0.0 : nz - 1.5);
  swirl::HarmonicField f(g, goal);
  f.setSolver(solver);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if (wall[(static_cast<std::size_t>(z) * n + y) * n + x]) f.markObstacle(swirl::Vec3(x + 0.5, y + 0.5, nz == 1 ? 0.0 : z + 0.5));
  const swirl::Vec3 start(1.5, 1.5, nz == 1 ? 0.0 : 1.5);  // the far corner from the goal
  const swirl::Vec3 beside(n / 2 + 5.5, n / 2 + 9.0, nz == 1 ? 0.0 : nz / 2 + 0.5);  // near the discovery below
  const auto readAll = [&](std::vector<double>& u) {
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) u[(static_cast<std::size_t>(z) * n + y) * n + x] = f.u(x, y, z);
  };
  std::vector<double> u(wall.size());
  auto t0 = Clock::now();
  f.solve();
  volatile double sink = f.direction(start).x();
  Result r{0.0, 0, 0.0, f.lastSolver(), f.lastPeels(), seconds(t0)};
  readAll(u);
  r.seconds = seconds(t0);
  int gx, gy, gz;
  f.cellOf(goal, gx, gy, gz);
  r.trapped = countTraps(u, wall, n, nz, f.index(gx, gy, gz), &r.smallest);
  // A small discovery: five new boundary cells near the middle, then the re-solve.
  for (int k = 0; k < 5; ++k) f.markObstacle(swirl::Vec3(n / 2 + 3.5 + k, n / 2 + 7.5, nz == 1 ? 0.0 : nz / 2 + 0.5));
  t0 = Clock::now();
  f.solve();
  sink = f.direction(beside).x();
  resolve->to_direction = seconds(t0);
  readAll(u);
  resolve->whole = seconds(t0);
  (void)sink;
  *bytes = f.memoryBytes();
  return r;
}

/// The map of a table row: 0 rooms with doors, 1 no walls, 2 a maze.
std::vector<std::uint8_t> mapOf(int n, int nz, int map) {
  return map == 2 ? mazeMap(n, 16) : roomsMap(n, nz, map == 1 ? 0 : nz == 1 ? 32 : 16);
}

/// The full solve to the first direction in a fresh process (this program again, with --cold): what a new agent
/// sees, with none of the memory that earlier fields in this process touched and freed. Median of 3, in seconds.
double coldSolve(int n, int nz, int map) {
  char self[4096] = {};
  if (readlink("/proc/self/exe", self, sizeof self - 1) <= 0) return 0.0;
  std::vector<double> times;
  for (int rep = 0; rep < 3; ++rep) {
    const std::string command =
        "'" + std::string(self) + "' --cold " + std::to_string(n) + " " + std::to_string(nz) + " " + std::to_string(map);
    FILE* const child = popen(command.c_str(), "r");
    double t = 0.0;
    if (child == nullptr || std::fscanf(child, "%lf", &t) != 1) t = 0.0;
    if (child != nullptr) pclose(child);
    times.push_back(t);
  }
  std::sort(times.begin(), times.end());
  return times[1];
}

/// Red-black SOR on u with the optimal omega for the square. Stopped when no cell changes by more than tol
/// (absolute), or by more than tol of its own value (relative: slow, but it keeps far, tiny u meaningful).
Result sor(const std::vector<std::uint8_t>& wall, int n, int nz, double tol, bool relative) {
  std::vector<double> u(wall.size(), 0.0);
  const std::size_t goal = (static_cast<std::size_t>(nz == 1 ? 0 : nz - 2) * n + (n - 2)) * n + (n - 2);
  u[goal] = 1.0;
  const double omega = 2.0 / (1.0 + std::sin(M_PI / n));
  const int dim = nz == 1 ? 2 : 3;
  const auto t0 = Clock::now();
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double change = 0.0;
    for (int colour = 0; colour < 2; ++colour)
      for (int z = 0; z < nz; ++z)
        for (int y = 0; y < n; ++y)
          for (int x = (y + z + colour) % 2; x < n; x += 2) {
            const std::size_t k = (static_cast<std::size_t>(z) * n + y) * n + x;
            if (wall[k] || k == goal) continue;
            double sum = 0.0;  // neighbours outside the grid and walls are u = 0
            if (x > 0) sum += u[k - 1];
            if (x < n - 1) sum += u[k + 1];
            if (y > 0) sum += u[k - n];
            if (y < n - 1) sum += u[k + n];
            if (dim == 3) {
              const std::size_t layer = static_cast<std::size_t>(n) * n;
              if (z > 0) sum += u[k - layer];
              if (z < nz - 1) sum += u[k + layer];
            }
            const double next = (1.0 - omega) * u[k] + omega * sum / (2 * dim);
            const double step = std::abs(next - u[k]);
            change = std::max(change, relative ? (next > 0.0 ? step / next : (step > 0.0 ? 1.0 : 0.0)) : step);
            u[k] = next;
          }
    if (change < tol) break;
  }
  Result r{seconds(t0), 0, 0.0};
  r.trapped = countTraps(u, wall, n, nz, goal, &r.smallest);
  return r;
}

}  // namespace

template <class Ordering>
void factorCostsWith(const char* name, int n, const Eigen::SparseMatrix<double>& m, int source);

/// Two other orderings, for comparison: the parts of the direct solve on the free cells of a rooms map with Eigen's
/// SimplicialLDLT in AMD order (swirl's before its slice dissection) and in METIS's. Any re-solve that reuses a factor
/// needs at least one solve with it, so that solve bounds such a re-solve from below.
void factorCosts(int n) {
  const auto wall = roomsMap(n, 1, 32);
  std::vector<int> number(wall.size(), -1);
  int unknowns = 0;
  for (std::size_t k = 0; k < wall.size(); ++k)
    if (!wall[k]) number[k] = unknowns++;
  std::vector<Eigen::Triplet<double>> entries;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int i = number[static_cast<std::size_t>(y) * n + x];
      if (i < 0) continue;
      entries.emplace_back(i, i, 4.0);  // walls and the outer boundary are u = 0
      const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& s : d) {
        const int a = x + s[0], b = y + s[1];
        if (a < 0 || b < 0 || a >= n || b >= n) continue;
        const int j = number[static_cast<std::size_t>(b) * n + a];
        if (j >= 0 && j > i) entries.emplace_back(j, i, -1.0);
      }
    }
  Eigen::SparseMatrix<double> m(unknowns, unknowns);
  m.setFromTriplets(entries.begin(), entries.end());
  const int source = number[static_cast<std::size_t>(n / 2 + 3) * n + n / 2 + 3];  // a free cell near the centre
  factorCostsWith<Eigen::AMDOrdering<int>>("Eigen, AMD", n, m, source);
  factorCostsWith<Eigen::MetisOrdering<int>>("Eigen, METIS", n, m, source);
}

template <class Ordering>
void factorCostsWith(const char* name, int n, const Eigen::SparseMatrix<double>& m, int source) {
  const auto unknowns = m.rows();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Ordering> ldlt;
  Clock::time_point t = Clock::now();
  ldlt.analyzePattern(m);
  const double analyse = seconds(t);
  t = Clock::now();
  ldlt.factorize(m);
  const double factor = seconds(t);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
  rhs[source] = 1.0;
  std::vector<double> solves;
  for (int rep = 0; rep < 5; ++rep) {
    t = Clock::now();
    const Eigen::VectorXd u = ldlt.solve(rhs);
    solves.push_back(seconds(t));
    if (!(u.sum() > 0.0)) std::printf("(the solve failed)\n");
  }
  std::sort(solves.begin(), solves.end());
  std::printf("| %d^2 | %s | %ld | %.0f ms | %.0f ms | %.1f ms | %.1f million |\n", n, name, static_cast<long>(unknowns),
              analyse * 1e3, factor * 1e3,
              solves[2] * 1e3, static_cast<double>(ldlt.matrixL().nestedExpression().nonZeros()) / 1e6);
}

/// The machine's cost of touching fresh memory, against memory already touched: a first solve allocates its factor,
/// so on a machine with slow page faults (a VM) that cost is part of it. A private anonymous mapping is fresh pages.
void firstTouch() {
  constexpr std::size_t bytes = 64u << 20;
  void* const map = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (map == MAP_FAILED) return;
  char* const fresh = static_cast<char*>(map);
  Clock::time_point t = Clock::now();
  std::memset(fresh, 1, bytes);
  const double first = seconds(t);
  t = Clock::now();
  std::memset(fresh, 2, bytes);
  const double again = seconds(t);
  munmap(map, bytes);
  std::printf("This machine writes 64 MiB of fresh memory in %.0f ms (%.2f ms per MiB), and the same memory again in "
              "%.1f ms.\n\n", first * 1e3, first * 1e3 / 64, again * 1e3);
}

/// Multigrid (with peeling) against the direct solve on the same maps, and what Automatic chooses.
void multigridTable(bool full) {
  std::printf("\nMultigrid-preconditioned CG with peeling (HarmonicSolver::Multigrid), medians of 3 fields:\n"
              "| grid | cells | multigrid full solve | peels | re-solve after 5 new cells, to the direction | no-trap | "
              "smallest u | direct full solve (whole field) | direct / multigrid | Automatic chooses | Automatic's full solve | "
              "SOR, relative 1e-6 (3-D) | its no-trap | SOR / multigrid |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  struct Case {
    int n, nz, map;  ///< map: 0 rooms with doors, 1 no walls, 2 maze
    bool run, direct;
  };
  const Case cases[] = {{512, 1, 0, true, true},   {512, 1, 1, true, true},   {512, 1, 2, true, true},
                        {1024, 1, 1, full, full}, {24, 24, 0, true, true},   {40, 40, 0, true, true},
                        {64, 64, 0, true, false}, {64, 64, 1, true, false}, {128, 128, 0, full, false}};
  for (const Case& c : cases) {
    if (!c.run) continue;
    const auto wall = mapOf(c.n, c.nz, c.map);
    const int reps = c.n * c.n * c.nz > 1'000'000 ? 1 : 3;
    const auto median = [&](swirl::HarmonicSolver solver, double* resolve) {
      std::vector<Result> runs;
      std::vector<double> resolves;
      for (int rep = 0; rep < reps; ++rep) {
        ReSolve rs;
        std::size_t bytes;
        runs.push_back(harmonic(wall, c.n, c.nz, solver, &rs, &bytes));
        resolves.push_back(rs.to_direction);
      }
      std::sort(runs.begin(), runs.end(), [](const Result& a, const Result& b) { return a.seconds < b.seconds; });
      std::sort(resolves.begin(), resolves.end());
      *resolve = resolves[resolves.size() / 2];
      return runs[runs.size() / 2];
    };
    double mg_resolve = 0.0, ignored = 0.0;
    const Result mg = median(swirl::HarmonicSolver::Multigrid, &mg_resolve);
    const std::string grid = (c.nz == 1 ? std::to_string(c.n) + "^2" : std::to_string(c.n) + "^3") +
                             (c.map == 1 ? ", no walls" : c.map == 2 ? ", maze" : "");
    std::printf("| %s | %zu | %.3f s%s | %d | %.0f ms | %s (%ld trapped) | %.2g |", grid.c_str(), wall.size(),
                mg.seconds, mg.used == swirl::HarmonicSolver::Multigrid ? "" : " (fell back to the direct solve)", mg.peels,
                mg_resolve * 1e3, mg.trapped ? "fails" : "passes", mg.trapped, mg.smallest);
    if (c.direct) {
      const Result d = median(swirl::HarmonicSolver::Direct, &ignored);
      std::printf(" %.3f s | %.2f |", d.seconds, d.seconds / mg.seconds);
      const Result a = median(swirl::HarmonicSolver::Automatic, &ignored);
      std::printf(" %s | %.3f s |", a.used == swirl::HarmonicSolver::Multigrid ? "multigrid" : "direct", a.seconds);
    } else {
      std::printf(" (not run: the factor's work grows as N^2 in 3-D) | | multigrid (3-D) | |");
    }
    if (c.nz > 1 && wall.size() <= 262144) {  // in 2-D it does not reach the no-trap quality (the first table)
      const Result sor_run = sor(wall, c.n, c.nz, 1e-6, true);
      std::printf(" %.3f s | %s (%ld trapped) | %.1f |\n", sor_run.seconds, sor_run.trapped ? "fails" : "passes",
                  sor_run.trapped, sor_run.seconds / mg.seconds);
    } else {
      std::printf(c.nz > 1 ? " (not run: 74 s at 64^3) | | |\n" : " | | |\n");
    }
    std::fflush(stdout);
  }
}

int main(int argc, char** argv) {
  const bool full = argc > 1 && std::strcmp(argv[1], "--full") == 0;
  // Flush denormals to zero: the iterative baseline runs about 100 times slower on them.
  _mm_setcsr(_mm_getcsr() | 0x8040);
  if (argc == 5 && std::strcmp(argv[1], "--cold") == 0) {  // coldSolve's child: one direct solve, its time
    const int n = std::atoi(argv[2]), nz = std::atoi(argv[3]), map = std::atoi(argv[4]);
    ReSolve ignored;
    std::size_t bytes;
    std::printf("%.6f\n", harmonic(mapOf(n, nz, map), n, nz, swirl::HarmonicSolver::Direct, &ignored, &bytes).to_direction);
    return 0;
  }
  firstTouch();  // first, before the solves have touched and freed memory of their own
  std::printf("A direct solve's field is back-substituted as it is read: \"to the direction\" is the solve and one "
              "direction() (what an agent waits for; after a re-solve, beside its discovery), \"whole field\" the solve "
              "and a read of every cell. \"Fresh process\": the first field of a new process (median of 3); \"in one "
              "process\": medians of 5 fields, each built after the last was freed, whose memory it reuses.\n"
              "| grid | cells | LDL' full solve to the direction, fresh process | in one process | whole field | "
              "re-solve after 5 new cells, to the direction | whole field | LDL' no-trap | smallest u | memory | "
              "SOR, absolute 1e-6 | its no-trap | SOR, relative 1e-6 | its no-trap | relative SOR / LDL' (whole field) |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  struct Case {
    int n, nz;
    bool sor;  ///< run the relative-tolerance SOR too (slow)
    bool run;
    int map = 0;  ///< 0: rooms with doors, 1: no walls, 2: a maze
  };
  const Case cases[] = {{128, 1, true, true},      {256, 1, true, true},   {512, 1, full, true},
                        {512, 1, false, true, 1},  {512, 1, false, true, 2}, {1024, 1, false, full},
                        {24, 24, true, true},      {40, 40, full, full}};
  for (const Case& c : cases) {
    if (!c.run) continue;
    const auto wall = mapOf(c.n, c.nz, c.map);
    const double cold = coldSolve(c.n, c.nz, c.map);
    // Medians of five fields built afresh: the machine is shared, and one sample moves by half.
    std::vector<double> fulls, firsts, resolves, resolves_whole;
    std::size_t bytes = 0;
    Result l{};
    for (int rep = 0; rep < 5; ++rep) {
      ReSolve rs;
      // The same map each time, so the same traps.
      l = harmonic(wall, c.n, c.nz, swirl::HarmonicSolver::Direct, &rs, &bytes);
      fulls.push_back(l.seconds);
      firsts.push_back(l.to_direction);
      resolves.push_back(rs.to_direction);
      resolves_whole.push_back(rs.whole);
    }
    for (auto* v : {&fulls, &firsts, &resolves, &resolves_whole}) std::sort(v->begin(), v->end());
    l.seconds = fulls[2];
    const std::string grid = (c.nz == 1 ? std::to_string(c.n) + "^2" : std::to_string(c.n) + "^3") + (c.map == 1 ? ", no walls" : c.map == 2 ? ", maze" : "");
    std::printf("| %s | %zu | %.3f s | %.3f s | %.3f s | %.1f ms | %.1f ms | %s (%ld trapped) | %.2g | %.0f MiB |",
                grid.c_str(), wall.size(), cold, firsts[2], l.seconds, resolves[2] * 1e3, resolves_whole[2] * 1e3,
                l.trapped ? "fails" : "passes", l.trapped, l.smallest, static_cast<double>(bytes) / 1048576.0);
    const Result a = sor(wall, c.n, c.nz, 1e-6, false);
    std::printf(" %.3f s | %s (%ld trapped) |", a.seconds, a.trapped ? "fails" : "passes", a.trapped);
    if (c.sor) {
      const Result s = sor(wall, c.n, c.nz, 1e-6, true);
      std::printf(" %.3f s | %s (%ld trapped) | %.1f |\n", s.seconds, s.trapped ? "fails" : "passes", s.trapped,
                  s.seconds / l.seconds);
    } else {
      std::printf(" (--full) | | |\n");
    }
    std::fflush(stdout);
  }
  multigridTable(full);
  std::printf("\nOther orderings, with Eigen's SimplicialLDLT (a factor-based re-solve needs at least one solve):\n"
              "| grid | ordering | unknowns | analysis | numeric factorization | one solve with the factor (median of 5) "
              "| nonzeros of L |\n|---|---|---|---|---|---|---|\n");
  for (int n : {128, 256, 512}) factorCosts(n);
  return 0;
}
