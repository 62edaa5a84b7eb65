#include "swirl/harmonic.hpp"

#include "grid_laplacian.hpp"
#include "huge_pages.hpp"
#include "multigrid.hpp"
#include "slice_dissection.hpp"

extern "C" {
#include <suitesparse/ldl.h>  // a C header without extern "C" of its own
}

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace swirl {

using detail::forEachFace;
using detail::HugePageVector;

namespace {
/// Automatic: 3-D maps with at least this many free cells are solved by multigrid.
constexpr std::int64_t kMultigrid3dFrom = 8'000;
/// Automatic, 2-D: maps with at least this many unknowns whose factor would hold more than kDenseFactor nonzeros per
/// unknown are solved by multigrid.
constexpr int kMultigrid2dFrom = 65'536;
constexpr std::int64_t kDenseFactor = 25;
/// Multigrid gives up after this many peels; Automatic leaves it after a field that needed more than kPeelsWorthIt.
constexpr int kMaxPeels = 64;
constexpr int kPeelsWorthIt = 4;

/// The gradient of the trilinear interpolant of the 2 x 2 x 2 corner values at the local coordinates t in [0, 1]^3:
/// along each axis, the differences of the four corner pairs that differ along it, weighted by the other two
/// coordinates.
Vec3 trilinearGradient(const double (&corner)[2][2][2], const double (&t)[3]) {
  Vec3 g = Vec3::Zero();
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        int lo[3], hi[3];
        const int other[2] = {i, j};
        double w = 1.0;
        for (int b = 0, o = 0; b < 3; ++b) {
          if (b == a) {
            lo[b] = 0;
            hi[b] = 1;
          } else {
            w *= other[o] ? t[b] : 1.0 - t[b];
            lo[b] = hi[b] = other[o++];
          }
        }
        g[a] += w * (corner[hi[0]][hi[1]][hi[2]] - corner[lo[0]][lo[1]][lo[2]]);
      }
  return g;
}

}  // namespace


GridSpec GridSpec::over(const Vec3& min, const Vec3& max, double cell, int dimension) {
  if (!(cell > 0.0)) throw std::invalid_argument("grid cell size must be > 0");
  GridSpec g;
  g.origin = min;
  g.cell = cell;
  g.nx = std::max(1, static_cast<int>(std::ceil((max.x() - min.x()) / cell)));
  g.ny = std::max(1, static_cast<int>(std::ceil((max.y() - min.y()) / cell)));
  g.nz = dimension == 3 ? std::max(1, static_cast<int>(std::ceil((max.z() - min.z()) / cell))) : 1;
  if (dimension == 2) g.origin.z() = -0.5 * cell;  // the z = 0 plane runs through the cell centres
  return g;
}

/// The sparse LDL' factorization of the free cells' M-matrix (SuiteSparse's LDL for the symbolic analysis, the full
/// factorization and the solves), with a partial refactorization after a discovery: a column of L changes only if
/// its column of the matrix changed or one below it in the elimination tree did, so only the changed columns and
/// their ancestors are recomputed (left-looking). Off the diagonal an M-matrix's factorization only adds terms of one
/// sign, and the triangular solves only add non-negative terms, so u stays accurate relative to its own size.
struct HarmonicField::Solver {
  HugePageVector<int> number;            ///< the unknown of each cell in the analysed pattern, or -1
  HugePageVector<std::int64_t> cell_of;  ///< the cell of each unknown
  HugePageVector<std::uint8_t> pinned;   ///< unknowns pinned (u = 0) since the analysis
  int pinned_count = 0;
  int unknowns = 0;
  bool analysed = false;

  // The matrix, its rows with ascending columns (grid_laplacian.hpp). It is symmetric, so a row is also a column:
  // LDL reads the entries on and above the diagonal, the partial refactorization those on and below.
  detail::RowMatrix a;
  // L (unit diagonal, strictly lower, compressed columns with ascending rows), D and the elimination tree.
  HugePageVector<int> l_start, l_row, parent, column_count, flag, pattern, visited;
  HugePageVector<double> l_value, d, work;
  HugePageVector<std::uint8_t> mark;  ///< scratch marks on columns, all clear between calls
  int epoch = 0;
  bool factorized = false;  ///< L and D are those of the matrix now, up to the columns a discovery changed
  // The solution in elimination order. After a solve it holds y = L^-1 b; x = L^-T D^-1 y is computed lazily, an
  // entry when first read (valueOf), since x's entry j needs only the entries on j's elimination-tree path up.
  HugePageVector<double> solution;
  HugePageVector<std::uint32_t> ready;  ///< ready[j] == generation: solution[j] holds x_j
  std::uint32_t generation = 0;
  int computed = 0;          ///< entries ready in this generation
  std::vector<int> path;     ///< valueOf's scratch

  void analyse();
  void factorize();
  /// The columns on the elimination-tree paths from `from` to the root, ascending.
  std::vector<int> pathsUp(const std::vector<int>& from);
  /// Recomputes the changed columns of L and their ancestors (the only columns a change reaches).
  void refactorize(const std::vector<int>& changed);
  void recomputeColumn(int j);
  /// Starts the solve of A x = b, whose right-hand side has ones at `support` (the goal's neighbours): the forward
  /// solve only. valueOf completes it an entry at a time.
  void solve(const std::vector<int>& support);
  /// x_j of the last solve. The first read of an entry back-substitutes the unready entries on its tree path up:
  /// L(i, k) != 0 makes i an ancestor of k, so those are the only entries x_k needs. The arithmetic is that of a
  /// full back substitution (ldl_ltsolve), term for term, so the result is the same to the bit.
  double valueOf(int j);
};

void HarmonicField::Solver::analyse() {
  const int n = unknowns;
  l_start.assign(static_cast<std::size_t>(n) + 1, 0);
  parent.assign(n, -1);
  column_count.assign(n, 0);
  flag.assign(n, 0);
  ldl_symbolic(n, a.start.data(), a.column.data(), l_start.data(), parent.data(), column_count.data(), flag.data(),
               nullptr, nullptr);
  analysed = true;
  factorized = false;
}

void HarmonicField::Solver::factorize() {
  const int n = unknowns;
  // Allocated here, not at the analysis: Automatic may choose multigrid from the analysis alone.
  l_row.assign(static_cast<std::size_t>(l_start[n]), 0);
  l_value.assign(static_cast<std::size_t>(l_start[n]), 0.0);
  d.assign(n, 0.0);
  work.assign(n, 0.0);
  pattern.assign(n, 0);
  visited.assign(n, 0);
  mark.assign(n, 0);
  epoch = 0;
  if (ldl_numeric(n, a.start.data(), a.column.data(), a.value.data(), l_start.data(), parent.data(),
                  column_count.data(), l_row.data(), l_value.data(), d.data(), work.data(), pattern.data(), flag.data(),
                  nullptr, nullptr) != n)
    throw std::runtime_error("harmonic field: factorization failed (a zero pivot)");
  factorized = true;
}

std::vector<int> HarmonicField::Solver::pathsUp(const std::vector<int>& from) {
  std::vector<int> columns;
  for (const int j : from)
    for (int k = j; k >= 0 && !mark[k]; k = parent[k]) {
      mark[k] = 1;
      columns.push_back(k);
    }
  for (const int k : columns) mark[k] = 0;
  std::sort(columns.begin(), columns.end());
  return columns;
}

void HarmonicField::Solver::refactorize(const std::vector<int>& changed) {
  for (const int j : pathsUp(changed)) recomputeColumn(j);
}

void HarmonicField::Solver::recomputeColumn(int j) {
  // The columns k < j with L(j, k) != 0: the elimination-tree paths up from the rows above the diagonal in column j.
  if (++epoch == 0) {
    std::fill(visited.begin(), visited.end(), 0);
    epoch = 1;
  }
  visited[j] = epoch;
  int count = 0;
  for (int q = a.start[j]; q < a.start[j + 1] && a.column[q] < j; ++q)
    for (int i = a.column[q]; visited[i] != epoch; i = parent[i]) {
      visited[i] = epoch;
      pattern[count++] = i;
    }
  for (int q = a.start[j]; q < a.start[j + 1]; ++q)  // the matrix's column j on and below the diagonal
    if (a.column[q] >= j) work[a.column[q]] = a.value[q];
  for (int c = 0; c < count; ++c) {
    const int k = pattern[c];
    const int* const begin = l_row.data() + l_start[k];
    const int* const end = l_row.data() + l_start[k + 1];
    const int at = static_cast<int>(std::lower_bound(begin, end, j) - l_row.data());
    const double ljk = l_value[at], scaled = ljk * d[k];
    work[j] -= ljk * scaled;
    for (int q = at + 1; q < l_start[k + 1]; ++q) work[l_row[q]] -= l_value[q] * scaled;
  }
  d[j] = work[j];
  work[j] = 0.0;
  if (!(d[j] > 0.0)) throw std::runtime_error("harmonic field: refactorization failed (a zero pivot)");
  for (int q = l_start[j]; q < l_start[j + 1]; ++q) {
    l_value[q] = work[l_row[q]] / d[j];
    work[l_row[q]] = 0.0;
  }
}

void HarmonicField::Solver::solve(const std::vector<int>& support) {
  const int n = unknowns;
  solution.assign(static_cast<std::size_t>(n), 0.0);
  for (const int j : support) solution[j] += 1.0;
  // Forward: L y = b is non-zero only on the elimination-tree paths up from b's non-zeros (the goal's neighbours),
  // since L(i, j) != 0 makes i an ancestor of j. So only those columns are visited.
  for (const int j : pathsUp(support)) {
    const double yj = solution[j];
    if (yj != 0.0)
      for (int q = l_start[j]; q < l_start[j + 1]; ++q) solution[l_row[q]] -= l_value[q] * yj;
  }
  if (ready.size() != static_cast<std::size_t>(n) || ++generation == 0) {
    ready.assign(static_cast<std::size_t>(n), 0);
    generation = 1;
  }
  computed = 0;
}

double HarmonicField::Solver::valueOf(int j) {
  if (ready[j] == generation) return solution[j];
  const auto substitute = [&](int k) {
    double x = solution[k] / d[k];
    for (int q = l_start[k]; q < l_start[k + 1]; ++q) x -= l_value[q] * solution[l_row[q]];
    solution[k] = x;
    ready[k] = generation;
  };
  path.clear();
  for (int k = j; k >= 0 && ready[k] != generation; k = parent[k]) path.push_back(k);
  for (auto k = path.rbegin(); k != path.rend(); ++k) substitute(*k);  // from the top: what x_k needs is ready
  computed += static_cast<int>(path.size());
  // A reader of much of the field (a picture, a test) gets the rest in one pass, in order. The ready entries are
  // closed under ancestors, so descending order has every entry's needs ready.
  if (computed > unknowns / 32) {
    for (int k = unknowns - 1; k >= 0; --k)
      if (ready[k] != generation) substitute(k);
    computed = unknowns;
  }
  return solution[j];
}

HarmonicField::HarmonicField(const GridSpec& grid, const Vec3& goal, ObstacleCondition condition)
    : grid_(grid), goal_(goal), condition_(condition), solver_(std::make_unique<Solver>()) {
  if (grid.cells() <= 0 || grid.cells() > 200'000'000) throw std::invalid_argument("grid has no cells or too many");
  obstacle_.assign(static_cast<std::size_t>(grid.cells()), 0);
  u_.assign(static_cast<std::size_t>(grid.cells()), 0.0);
  int ix, iy, iz;
  cellOf(goal, ix, iy, iz);
  goal_cell_ = index(ix, iy, iz);
}

HarmonicField::~HarmonicField() = default;
HarmonicField::HarmonicField(HarmonicField&&) noexcept = default;
HarmonicField& HarmonicField::operator=(HarmonicField&&) noexcept = default;

void HarmonicField::cellOf(const Vec3& x, int& ix, int& iy, int& iz) const {
  const Vec3 f = (x - grid_.origin) / grid_.cell;
  ix = std::clamp(static_cast<int>(std::floor(f.x())), 0, grid_.nx - 1);
  iy = std::clamp(static_cast<int>(std::floor(f.y())), 0, grid_.ny - 1);
  iz = std::clamp(static_cast<int>(std::floor(f.z())), 0, grid_.nz - 1);
}

bool HarmonicField::markObstacle(const Vec3& point) {
  const Vec3 f = (point - grid_.origin) / grid_.cell;
  if (f.x() < 0 || f.y() < 0 || f.z() < 0 || f.x() >= grid_.nx || f.y() >= grid_.ny || f.z() >= grid_.nz) return false;
  int ix, iy, iz;
  cellOf(point, ix, iy, iz);
  const std::int64_t k = index(ix, iy, iz);
  if (k == goal_cell_ || obstacle_[k]) return false;
  obstacle_[k] = 1;
  ++obstacle_count_;
  discovered_.push_back(k);
  return true;
}

int HarmonicField::markObstacles(const std::vector<Obstacle>& obstacles, double clearance) {
  int added = 0;
  for (int iz = 0; iz < grid_.nz; ++iz)
    for (int iy = 0; iy < grid_.ny; ++iy)
      for (int ix = 0; ix < grid_.nx; ++ix) {
        const Vec3 c = grid_.origin + grid_.cell * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
        for (const Obstacle& o : obstacles)
          if (nearestBoundary(o, c).signed_distance <= clearance) {
            added += markObstacle(c);
            break;
          }
      }
  return added;
}

bool HarmonicField::computeMultigridField() {
  const std::int64_t n = grid_.cells();
  const detail::GridMap map{grid_, obstacle_, goal_cell_, condition_};
  // The unknowns: the free cells joined to the goal, the goal excepted, in ascending cell order.
  HugePageVector<int> number;
  markJoinedToTheGoal(map, number);
  detail::GridProblem problem;
  problem.size = {grid_.nx, grid_.ny, grid_.nz};
  for (std::int64_t k = 0; k < n; ++k)
    if (number[k] >= 0) {
      number[k] = static_cast<int>(problem.cell.size());
      problem.cell.push_back(k);
    }
  const int unknowns = static_cast<int>(problem.cell.size());
  HugePageVector<double> b;
  detail::assembleLaplacian(map, number, problem.cell, problem.a, &b);
  HugePageVector<double> x;
  detail::PeelingStats stats;
  const bool finished = detail::solveByPeeling(problem, b, x, kMaxPeels, &stats);
  last_peels_ = stats.peels;
  if (!finished) return false;
  // The field is kept only if it has no trap: every unknown has u > 0 and a face neighbour with a larger u.
  std::fill(u_.begin(), u_.end(), 0.0);
  u_[goal_cell_] = 1.0;
  for (int i = 0; i < unknowns; ++i) u_[problem.cell[i]] = x[i];
  for (int i = 0; i < unknowns; ++i) {
    const double here = x[i];
    bool up = false;
    forEachFace(grid_, problem.cell[i], [&](std::int64_t m) { up = up || (m >= 0 && u_[m] > here); });
    if (!(here > 0.0) || !up) return false;
  }
  return true;
}

/// A multigrid solve; on success the direct solver's pattern no longer follows the map (a later direct solve
/// analyses afresh). In Automatic mode, a field that needed many peels (a cluttered map, where the direct solve is
/// cheap) or failed sends the later solves to the direct solver.
bool HarmonicField::trySolveByMultigrid() {
  const bool ok = computeMultigridField();
  solver_ = std::make_unique<Solver>();
  discovered_.clear();
  if (choice_ == HarmonicSolver::Automatic && (!ok || last_peels_ > kPeelsWorthIt)) plan_ = Plan::Direct;
  if (!ok) return false;
  last_solver_ = HarmonicSolver::Multigrid;
  store_ = FieldStore::Grid;
  ++solves_;
  return true;
}

void HarmonicField::solve() {
  if (choice_ == HarmonicSolver::Automatic && plan_ == Plan::Undecided) plan_ = decidePlan();
  const bool multigrid = choice_ == HarmonicSolver::Multigrid ||
                         (choice_ == HarmonicSolver::Automatic && plan_ == Plan::Multigrid);
  if (multigrid && trySolveByMultigrid()) return;
  solveDirect();  // chosen, or the multigrid field had a trap
}

/// Automatic (docs/performance.md): multigrid where the direct factor would be dense. In 3-D its work grows as N^2,
/// so large 3-D maps go to multigrid at once. Otherwise the direct solver's analysis tells: open space (512^2 with
/// no walls: 39 nonzeros of L per unknown, against 12 for rooms and 18 for a maze) on a large map. Undecided while
/// no cell is joined to the goal.
HarmonicField::Plan HarmonicField::decidePlan() {
  if (grid_.dimension() == 3 && grid_.cells() - obstacle_count_ >= kMultigrid3dFrom) return Plan::Multigrid;
  updateDirectMatrix();
  Solver& s = *solver_;
  if (s.unknowns == 0) return Plan::Undecided;
  if (!s.analysed) s.analyse();
  const bool dense = s.unknowns >= kMultigrid2dFrom &&
                     s.l_start[s.unknowns] > kDenseFactor * static_cast<std::int64_t>(s.unknowns);
  return dense ? Plan::Multigrid : Plan::Direct;
}

/// The direct solver's matrix for the map now. The unknowns are the free cells a path joined to the goal at the
/// last numbering, in elimination order. A discovery pins the unknowns it turns into obstacles: each stays in the
/// pattern as a decoupled row (u = 0) with explicit zeros, so only the changed part of the factor is recomputed. A
/// region a discovery cuts off keeps its unknowns; with no source left, its u solves to exactly 0 (every term
/// joining it to the goal is an exact zero). Once a tenth of the unknowns are pinned, a fresh numbering drops the
/// pinned and the cut-off cells. Returns the unknowns whose rows changed since the last factorization.
std::vector<int> HarmonicField::updateDirectMatrix() {
  Solver& s = *solver_;
  const detail::GridMap map{grid_, obstacle_, goal_cell_, condition_};
  std::vector<int> newly_pinned;
  if (s.analysed)
    for (const std::int64_t k : discovered_) {
      const int i = s.number[k];
      if (i >= 0 && !s.pinned[i]) {
        s.pinned[i] = 1;
        newly_pinned.push_back(i);
      }
    }
  discovered_.clear();
  s.pinned_count += static_cast<int>(newly_pinned.size());
  if (!s.analysed || static_cast<std::int64_t>(s.pinned_count) * 10 > s.unknowns) {
    markJoinedToTheGoal(map, s.number);
    s.cell_of = detail::SliceDissection(s.number, grid_.nx, grid_.ny, grid_.nz).order();
    s.unknowns = static_cast<int>(s.cell_of.size());
    for (int i = 0; i < s.unknowns; ++i) s.number[s.cell_of[i]] = i;
    s.pinned.assign(static_cast<std::size_t>(s.unknowns), 0);
    s.pinned_count = 0;
    detail::assembleLaplacian(map, s.number, s.cell_of, s.a, nullptr);
    s.analysed = false;
    return {};
  }
  // Only the rows of the newly pinned cells and of their neighbours change (the couplings, and the diagonals with
  // Neumann obstacles).
  std::vector<int> changed;
  for (const int i : newly_pinned) {
    changed.push_back(i);
    forEachFace(grid_, s.cell_of[i], [&](std::int64_t m) {
      if (m >= 0 && s.number[m] >= 0) changed.push_back(s.number[m]);
    });
  }
  for (const int i : changed) detail::refreshRow(map, s.cell_of, s.pinned, i, s.a);
  return changed;
}

void HarmonicField::solveDirect() {
  last_solver_ = HarmonicSolver::Direct;
  store_ = FieldStore::Grid;  // until the solve below finishes; reads see u_ (zeros, or a multigrid field) meanwhile
  const std::vector<int> changed = updateDirectMatrix();
  Solver& s = *solver_;
  if (s.unknowns > 0) {
    if (!s.analysed) s.analyse();
    if (!s.factorized) s.factorize();
    else s.refactorize(changed);
    std::vector<int> support;  // u = 1 at the goal, moved to the right-hand side
    forEachFace(grid_, goal_cell_, [&](std::int64_t m) {
      if (m >= 0 && s.number[m] >= 0 && !s.pinned[s.number[m]]) support.push_back(s.number[m]);
    });
    s.solve(support);
  }
  store_ = FieldStore::DirectSolution;
  ++solves_;
}

double HarmonicField::valueAt(std::int64_t k) const {
  if (store_ == FieldStore::Grid) return u_[k];
  if (k == goal_cell_) return 1.0;
  Solver& s = *solver_;
  const int i = s.number.empty() ? -1 : s.number[k];
  return i < 0 || s.pinned[i] ? 0.0 : std::max(0.0, s.valueOf(i));
}

double HarmonicField::u(int ix, int iy, int iz) const { return valueAt(index(ix, iy, iz)); }
bool HarmonicField::isObstacle(int ix, int iy, int iz) const { return obstacle_[index(ix, iy, iz)] != 0; }

Vec3 HarmonicField::direction(const Vec3& x) const {
  const int dim = grid_.dimension();
  // Cell centres are the nodes; interpolate over the box of 2^dim nodes around x.
  const Vec3 f = (x - grid_.origin) / grid_.cell - Vec3::Constant(0.5);
  int base[3];
  double t[3];
  const int size[3] = {grid_.nx, grid_.ny, grid_.nz};
  for (int a = 0; a < 3; ++a) {
    if (a == 2 && dim == 2) {
      base[a] = 0;
      t[a] = 0.0;
      continue;
    }
    base[a] = std::clamp(static_cast<int>(std::floor(f[a])), 0, std::max(0, size[a] - 2));
    t[a] = std::clamp(f[a] - base[a], 0.0, 1.0);
  }
  const int cz = dim == 3 ? 2 : 1;
  double corner[2][2][2] = {};
  double largest = 0.0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < cz; ++k) {
        const int ix = std::min(base[0] + i, grid_.nx - 1), iy = std::min(base[1] + j, grid_.ny - 1),
                  iz = std::min(base[2] + k, grid_.nz - 1);
        corner[i][j][k] = valueAt(index(ix, iy, iz));
        largest = std::max(largest, corner[i][j][k]);
      }
  Vec3 g = Vec3::Zero();
  if (largest > 0.0) {
    // Scale by the largest corner first: u may be 1e-200 here, and only the direction matters.
    for (auto& plane : corner)
      for (auto& row : plane)
        for (double& c : row) c /= largest;
    const auto lerp = [](double a, double b, double s) { return a + (b - a) * s; };
    if (dim == 2) {
      g.x() = lerp(corner[1][0][0] - corner[0][0][0], corner[1][1][0] - corner[0][1][0], t[1]);
      g.y() = lerp(corner[0][1][0] - corner[0][0][0], corner[1][1][0] - corner[1][0][0], t[0]);
    } else {
      g = trilinearGradient(corner, t);
    }
  }
  const double norm = g.norm();
  if (norm > 1e-12) return g / norm;
  return towardsBestNeighbour(x);  // a flat interpolant: a saddle of the interpolation, or a cell beside the goal
}

/// The unit vector from x to the centre of the neighbouring cell (of the 3^dim - 1) with the largest u above that of
/// x's own cell; zero if there is none.
Vec3 HarmonicField::towardsBestNeighbour(const Vec3& x) const {
  const int dim = grid_.dimension();
  int ix, iy, iz;
  cellOf(x, ix, iy, iz);
  double best = valueAt(index(ix, iy, iz));
  Vec3 to = Vec3::Zero();
  for (int dz = (dim == 3 ? -1 : 0); dz <= (dim == 3 ? 1 : 0); ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = ix + dx, jy = iy + dy, jz = iz + dz;
        if (jx < 0 || jy < 0 || jz < 0 || jx >= grid_.nx || jy >= grid_.ny || jz >= grid_.nz) continue;
        const double v = valueAt(index(jx, jy, jz));
        if (v > best) {
          best = v;
          to = grid_.origin + grid_.cell * Vec3(jx + 0.5, jy + 0.5, jz + 0.5) - x;
          if (dim == 2) to.z() = 0.0;
        }
      }
  return to.norm() > 0.0 ? Vec3(to.normalized()) : Vec3(Vec3::Zero());
}

std::size_t HarmonicField::memoryBytes() const {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  const Solver& s = *solver_;
  return bytes(obstacle_) + bytes(u_) + bytes(s.number) + bytes(s.cell_of) + bytes(s.pinned) +
         bytes(s.a.start) + bytes(s.a.column) + bytes(s.a.value) + bytes(s.l_start) + bytes(s.l_row) +
         bytes(s.parent) + bytes(s.column_count) + bytes(s.flag) + bytes(s.pattern) + bytes(s.visited) +
         bytes(s.l_value) + bytes(s.d) + bytes(s.work) + bytes(s.mark) + bytes(s.solution) + bytes(s.ready) +
         bytes(s.path);
}

}  // namespace swirl
