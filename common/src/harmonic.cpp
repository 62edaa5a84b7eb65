#include "swirl/harmonic.hpp"

#include "huge_pages.hpp"
#include "multigrid.hpp"

#include <suitesparse/amd.h>
extern "C" {
#include <suitesparse/ldl.h>  // a C header without extern "C" of its own
}

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace swirl {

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

/// visit(m) for the 2 * dim faces of cell k, in ascending order (-z, -y, -x, +x, +y, +z): m is the cell across the
/// face, or -1 where the face is on the grid's outer boundary.
template <class Visit>
void forEachFace(const GridSpec& g, std::int64_t k, Visit&& visit) {
  const int dim = g.dimension();
  const std::int64_t step[3] = {1, g.nx, static_cast<std::int64_t>(g.nx) * g.ny};
  const int size[3] = {g.nx, g.ny, g.nz};
  const int at[3] = {static_cast<int>(k % g.nx), static_cast<int>((k / g.nx) % g.ny), static_cast<int>(k / step[2])};
  for (int a = dim - 1; a >= 0; --a) visit(at[a] > 0 ? k - step[a] : std::int64_t{-1});
  for (int a = 0; a < dim; ++a) visit(at[a] + 1 < size[a] ? k + step[a] : std::int64_t{-1});
}

/// number[c] = 0 for the free cells a path of free cells joins to the goal (the goal excepted), else -1.
void markJoinedToTheGoal(const GridSpec& g, const std::vector<std::uint8_t>& obstacle, std::int64_t goal,
                         HugePageVector<int>& number) {
  number.assign(static_cast<std::size_t>(g.cells()), -1);
  HugePageVector<std::int64_t> queue{goal};
  number[goal] = 0;
  for (std::size_t head = 0; head < queue.size(); ++head)
    forEachFace(g, queue[head], [&](std::int64_t m) {
      if (m >= 0 && !obstacle[m] && number[m] < 0) {
        number[m] = 0;
        queue.push_back(m);
      }
    });
  number[goal] = -1;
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

/// The free cells' elimination order: nested dissection by grid slices. A box of unknowns is split by the row,
/// column or (in 3-D) plane with the fewest unknowns among those that leave at least a fifth on each side, so a
/// wall with a door is a separator of a few cells; the two halves come first and the slice last. With the 5-point
/// (7-point) stencil a whole slice separates its two sides. Small boxes are ordered by AMD. A table of prefix counts
/// gives any box's unknowns in O(1), so choosing a split costs the box's extent, not its volume, and a leaf that is a
/// full box (open space) reuses the order of an earlier full box of the same size (AMD is deterministic).
class SliceDissection {
 public:
  SliceDissection(const HugePageVector<int>& number, int nx, int ny, int nz) : number_(number), size_{nx, ny, nz} {
    // prefix_(x, y, z): the unknowns in [0, x) x [0, y) x [0, z).
    const std::int64_t px = nx + 1, py = ny + 1;
    prefix_.assign(static_cast<std::size_t>(px * py * (nz + 1)), 0);
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y) {
        int row = 0;
        for (int x = 0; x < nx; ++x) {
          row += number_[index(x, y, z)] >= 0;
          const std::int64_t at = ((z + 1) * py + (y + 1)) * px + (x + 1);
          prefix_[at] = row + prefix_[at - px] + prefix_[at - px * py] - prefix_[at - px - px * py];
        }
      }
  }

  /// The cells of the unknowns (number >= 0), in elimination order.
  HugePageVector<std::int64_t> order() {
    order_.clear();
    order_.reserve(number_.size());
    split({0, 0, 0}, {size_[0], size_[1], size_[2]});
    return std::move(order_);
  }

 private:
  using Box = std::array<int, 3>;
  /// Boxes with at most this many unknowns (about a room of the bench's rooms map) are ordered by AMD: on small
  /// pieces minimum degree finds less fill than dissection (512^2 rooms: 3.0 against 4.1 million nonzeros in L).
  static constexpr int kLeaf = 1000;

  std::int64_t index(int x, int y, int z) const { return (static_cast<std::int64_t>(z) * size_[1] + y) * size_[0] + x; }

  /// The unknowns in [lo, hi).
  int count(const Box& lo, const Box& hi) const {
    const std::int64_t px = size_[0] + 1, py = size_[1] + 1;
    const auto p = [&](int x, int y, int z) { return prefix_[(static_cast<std::int64_t>(z) * py + y) * px + x]; };
    return p(hi[0], hi[1], hi[2]) - p(lo[0], hi[1], hi[2]) - p(hi[0], lo[1], hi[2]) - p(hi[0], hi[1], lo[2]) +
           p(lo[0], lo[1], hi[2]) + p(lo[0], hi[1], lo[2]) + p(hi[0], lo[1], lo[2]) - p(lo[0], lo[1], lo[2]);
  }

  template <class Visit>
  void forEach(const Box& lo, const Box& hi, Visit&& visit) const {
    for (int z = lo[2]; z < hi[2]; ++z)
      for (int y = lo[1]; y < hi[1]; ++y)
        for (int x = lo[0]; x < hi[0]; ++x)
          if (number_[index(x, y, z)] >= 0) visit(x, y, z);
  }

  void split(const Box& lo, const Box& hi) {
    const int total = count(lo, hi);
    if (total == 0) return;
    if (total > kLeaf) {
      int best_axis = -1, best_slice = 0, best_cost = 0, best_off = 0;
      for (int a = 0; a < 3; ++a) {
        const int extent = hi[a] - lo[a];
        Box slice_lo = lo, slice_hi = hi;
        int before = 0;
        for (int s = 0; s < extent; ++s) {
          slice_lo[a] = lo[a] + s;
          slice_hi[a] = lo[a] + s + 1;
          const int here = count(slice_lo, slice_hi), after = total - before - here;
          // Balanced: at least a fifth of the unknowns on each side; then the fewest in the slice, then the middle.
          if (5 * before >= total && 5 * after >= total) {
            const int off = std::abs(2 * s - extent);
            if (best_axis < 0 || here < best_cost || (here == best_cost && off < best_off)) {
              best_axis = a;
              best_slice = lo[a] + s;
              best_cost = here;
              best_off = off;
            }
          }
          before += here;
        }
      }
      if (best_axis >= 0) {
        Box left_hi = hi, right_lo = lo, slice_lo = lo, slice_hi = hi;
        left_hi[best_axis] = best_slice;
        right_lo[best_axis] = best_slice + 1;
        slice_lo[best_axis] = best_slice;
        slice_hi[best_axis] = best_slice + 1;
        split(lo, left_hi);
        split(right_lo, hi);
        forEach(slice_lo, slice_hi, [&](int x, int y, int z) { order_.push_back(index(x, y, z)); });
        return;
      }
    }
    leaf(lo, hi, total);
  }

  /// A small box of `unknowns` unknowns: AMD on its cells' graph.
  void leaf(const Box& lo, const Box& hi, int unknowns) {
    cells_.clear();
    forEach(lo, hi, [&](int x, int y, int z) { cells_.push_back(index(x, y, z)); });  // ascending
    const Box extent = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    const bool full = unknowns == extent[0] * extent[1] * extent[2];
    if (full) {
      for (const auto& [size, permutation] : full_boxes_)
        if (size == extent) {
          for (const int i : permutation) order_.push_back(cells_[i]);
          return;
        }
    }
    if (local_.empty()) local_.assign(number_.size(), -1);
    for (int i = 0; i < unknowns; ++i) local_[cells_[i]] = i;
    start_.assign(static_cast<std::size_t>(unknowns) + 1, 0);
    row_.clear();
    const std::int64_t step[3] = {1, size_[0], static_cast<std::int64_t>(size_[0]) * size_[1]};
    for (int i = 0; i < unknowns; ++i) {
      const std::int64_t c = cells_[i];
      const int at[3] = {static_cast<int>(c % size_[0]), static_cast<int>((c / size_[0]) % size_[1]),
                         static_cast<int>(c / step[2])};
      for (int a = 2; a >= 0; --a)  // ascending neighbours: -z, -y, -x, then +x, +y, +z
        if (at[a] > lo[a]) {
          const int j = local_[c - step[a]];
          if (j >= 0) row_.push_back(j);
        }
      for (int a = 0; a < 3; ++a)
        if (at[a] + 1 < hi[a]) {
          const int j = local_[c + step[a]];
          if (j >= 0) row_.push_back(j);
        }
      start_[i + 1] = static_cast<int>(row_.size());
    }
    for (const std::int64_t c : cells_) local_[c] = -1;
    permutation_.resize(static_cast<std::size_t>(unknowns));
    if (unknowns > 2 &&
        amd_order(unknowns, start_.data(), row_.data(), permutation_.data(), nullptr, nullptr) >= AMD_OK) {
      for (const int i : permutation_) order_.push_back(cells_[i]);
      if (full) full_boxes_.emplace_back(extent, permutation_);
    } else {
      for (const std::int64_t c : cells_) order_.push_back(c);
    }
  }

  const HugePageVector<int>& number_;
  const std::array<int, 3> size_;
  HugePageVector<int> prefix_;
  HugePageVector<std::int64_t> order_;
  std::vector<std::int64_t> cells_;
  std::vector<int> start_, row_, permutation_;
  std::vector<int> local_;  ///< a leaf's own number of each of its cells, else -1
  std::vector<std::pair<Box, std::vector<int>>> full_boxes_;  ///< the AMD order of each full box size seen
};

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

  // The matrix's upper triangle (LDL's input), in compressed columns with ascending rows. The partial
  // refactorization reads the lower triangle's columns from the grid (`lowerColumn` in solve()), so it is not stored.
  HugePageVector<int> upper_start, upper_row;
  HugePageVector<double> upper_value;
  // L (unit diagonal, strictly lower, compressed columns with ascending rows), D and the elimination tree.
  HugePageVector<int> l_start, l_row, parent, column_count, flag, pattern, visited;
  HugePageVector<double> l_value, d, work;
  HugePageVector<std::uint8_t> mark;  ///< scratch marks on columns, all clear between calls
  int epoch = 0;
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
  /// Recomputes the changed columns of L and their ancestors (the only columns a change reaches). lower_column(j,
  /// emit) calls emit(row, value) for each entry of the matrix's column j on and below the diagonal.
  template <class LowerColumn>
  void refactorize(const std::vector<int>& changed, LowerColumn&& lower_column);
  template <class LowerColumn>
  void recomputeColumn(int j, LowerColumn& lower_column);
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
  ldl_symbolic(n, upper_start.data(), upper_row.data(), l_start.data(), parent.data(), column_count.data(), flag.data(),
               nullptr, nullptr);
  analysed = true;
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
  if (ldl_numeric(n, upper_start.data(), upper_row.data(), upper_value.data(), l_start.data(), parent.data(),
                  column_count.data(), l_row.data(), l_value.data(), d.data(), work.data(), pattern.data(), flag.data(),
                  nullptr, nullptr) != n)
    throw std::runtime_error("harmonic field: factorization failed (a zero pivot)");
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

template <class LowerColumn>
void HarmonicField::Solver::refactorize(const std::vector<int>& changed, LowerColumn&& lower_column) {
  for (const int j : pathsUp(changed)) recomputeColumn(j, lower_column);
}

template <class LowerColumn>
void HarmonicField::Solver::recomputeColumn(int j, LowerColumn& lower_column) {
  // The columns k < j with L(j, k) != 0: the elimination-tree paths up from the upper column j's rows.
  if (++epoch == 0) {
    std::fill(visited.begin(), visited.end(), 0);
    epoch = 1;
  }
  visited[j] = epoch;
  int count = 0;
  for (int q = upper_start[j]; q < upper_start[j + 1]; ++q)
    for (int i = upper_row[q]; visited[i] != epoch; i = parent[i]) {
      visited[i] = epoch;
      pattern[count++] = i;
    }
  lower_column(j, [&](int row, double value) { work[row] = value; });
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
  const int dim = grid_.dimension();
  // The unknowns: the free cells joined to the goal, the goal excepted, in ascending cell order.
  HugePageVector<int> number;
  markJoinedToTheGoal(grid_, obstacle_, goal_cell_, number);
  detail::GridProblem problem;
  problem.size = {grid_.nx, grid_.ny, grid_.nz};
  for (std::int64_t k = 0; k < n; ++k)
    if (number[k] >= 0) {
      number[k] = static_cast<int>(problem.cell.size());
      problem.cell.push_back(k);
    }
  const int unknowns = static_cast<int>(problem.cell.size());
  HugePageVector<double> b(unknowns, 0.0);
  detail::RowMatrix& a = problem.a;
  a.column.reserve(static_cast<std::size_t>(unknowns) * (2 * dim + 1));
  a.value.reserve(a.column.capacity());
  for (int i = 0; i < unknowns; ++i) {
    const std::int64_t k = problem.cell[i];
    double diagonal = 2.0 * dim;
    bool placed = false;
    const auto place = [&] {
      a.column.push_back(i);
      a.value.push_back(0.0);  // set below
      placed = true;
    };
    std::size_t at_diagonal = 0;
    forEachFace(grid_, k, [&](std::int64_t m) {
      if (m < 0) return;  // the outer boundary: u = 0 (Dirichlet always)
      if (!placed && m > k) {
        at_diagonal = a.column.size();
        place();
      }
      if (number[m] >= 0) {
        a.column.push_back(number[m]);
        a.value.push_back(-1.0);
      } else if (m == goal_cell_) {
        b[i] += 1.0;  // u = 1 at the goal, moved to the right-hand side
      } else if (condition_ == ObstacleCondition::Neumann) {
        diagonal -= 1.0;  // a face on a known obstacle reflects
      }
    });
    if (!placed) {
      at_diagonal = a.column.size();
      place();
    }
    a.value[at_diagonal] = diagonal;
    a.start.push_back(static_cast<int>(a.column.size()));
  }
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
  if (choice_ == HarmonicSolver::Automatic && (!ok || last_peels_ > kPeelsWorthIt)) automatic_multigrid_ = false;
  if (!ok) return false;
  last_solver_ = HarmonicSolver::Multigrid;
  lazy_ = false;
  ++solves_;
  return true;
}

void HarmonicField::solve() {
  // Automatic (docs/performance.md): in 3-D the direct factor's work grows as N^2, so large 3-D maps go to
  // multigrid; in 2-D the choice waits for the direct solver's analysis (below).
  if (choice_ == HarmonicSolver::Automatic && !decided_ && grid_.dimension() == 3 &&
      grid_.cells() - obstacle_count_ >= kMultigrid3dFrom) {
    decided_ = true;
    automatic_multigrid_ = true;
  }
  if ((choice_ == HarmonicSolver::Multigrid || (choice_ == HarmonicSolver::Automatic && automatic_multigrid_)) &&
      trySolveByMultigrid())
    return;
  last_solver_ = HarmonicSolver::Direct;
  lazy_ = false;  // until the solve below finishes; reads see u_ (zeros, or a multigrid field) meanwhile
  const int dim = grid_.dimension();

  // The unknowns are the free cells a path joined to the goal at the last analysis, numbered in elimination order.
  // A discovery pins the unknowns it turns into obstacles: each stays in the pattern as a decoupled row (u = 0) with
  // explicit zeros, so only the changed part of the factor is recomputed. A region a discovery cuts off keeps its
  // unknowns; with no source left, its u solves to exactly 0 (every term joining it to the goal is an exact zero).
  // Once a tenth of the unknowns are pinned, a fresh analysis drops the pinned and the cut-off cells.
  Solver& s = *solver_;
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
    // The free cells joined to the goal are the unknowns, the goal excepted.
    markJoinedToTheGoal(grid_, obstacle_, goal_cell_, s.number);
    s.cell_of = SliceDissection(s.number, grid_.nx, grid_.ny, grid_.nz).order();
    s.unknowns = static_cast<int>(s.cell_of.size());
    for (int i = 0; i < s.unknowns; ++i) s.number[s.cell_of[i]] = i;
    s.pinned.assign(static_cast<std::size_t>(s.unknowns), 0);
    s.pinned_count = 0;
    newly_pinned.clear();
    // The pattern: the upper triangle, column by column, with ascending rows.
    s.upper_start.assign(static_cast<std::size_t>(s.unknowns) + 1, 0);
    s.upper_row.clear();
    s.upper_row.reserve(static_cast<std::size_t>(s.unknowns) * (dim + 1));  // at most this
    for (int i = 0; i < s.unknowns; ++i) {
      std::array<int, 6> coupled;
      int couplings = 0;
      forEachFace(grid_, s.cell_of[i], [&](std::int64_t m) {
        if (m >= 0 && s.number[m] >= 0) coupled[couplings++] = s.number[m];
      });
      for (int c = 1; c < couplings; ++c)  // ascending (insertion sort of at most six)
        for (int e = c; e > 0 && coupled[e - 1] > coupled[e]; --e) std::swap(coupled[e - 1], coupled[e]);
      for (int c = 0; c < couplings && coupled[c] < i; ++c) s.upper_row.push_back(coupled[c]);
      s.upper_row.push_back(i);
      s.upper_start[i + 1] = static_cast<int>(s.upper_row.size());
    }
    s.upper_value.assign(s.upper_row.size(), 0.0);
    s.analysed = false;
  }

  // The values. A free cell's diagonal counts its 2 * dim faces, less (with Neumann obstacles) the faces on known
  // obstacles; a coupling of two free unknowns is -1. A cell pinned since the analysis (u = 0) is a decoupled row:
  // diagonal 1, couplings explicit zeros. Outside the grid is the outer boundary, V = 1 (u = 0): Dirichlet always.
  const int unknowns = s.unknowns;
  const auto diagonalOf = [&](int i) {
    if (s.pinned[i]) return 1.0;
    double diagonal = 2.0 * dim;
    if (condition_ == ObstacleCondition::Neumann)
      forEachFace(grid_, s.cell_of[i], [&](std::int64_t m) { diagonal -= m >= 0 && obstacle_[m] ? 1.0 : 0.0; });
    return diagonal;
  };
  const auto coupling = [&](int i, int j) { return s.pinned[i] || s.pinned[j] ? 0.0 : -1.0; };
  // After a discovery only the columns of the newly pinned cells and of their neighbours change (the couplings, and
  // the diagonals with Neumann obstacles). The partial refactorization reads its columns of the lower triangle
  // from the grid; the stored upper triangle is LDL's input to a full factorization, which follows an analysis.
  std::vector<int> changed;
  if (s.analysed) {
    for (const int i : newly_pinned) {
      changed.push_back(i);
      forEachFace(grid_, s.cell_of[i], [&](std::int64_t m) {
        if (m >= 0 && s.number[m] >= 0) changed.push_back(s.number[m]);
      });
    }
  } else {
    for (int i = 0; i < unknowns; ++i)
      for (int q = s.upper_start[i]; q < s.upper_start[i + 1]; ++q)
        s.upper_value[q] = s.upper_row[q] == i ? diagonalOf(i) : coupling(s.upper_row[q], i);
  }
  const auto lowerColumn = [&](int j, auto&& emit) {  // the diagonal, then the couplings below it
    emit(j, diagonalOf(j));
    forEachFace(grid_, s.cell_of[j], [&](std::int64_t m) {
      const int row = m >= 0 ? s.number[m] : -1;
      if (row > j) emit(row, coupling(row, j));
    });
  };
  std::vector<int> support;  // u = 1 at the goal, moved to the right-hand side
  forEachFace(grid_, goal_cell_, [&](std::int64_t m) {
    if (m >= 0 && s.number[m] >= 0 && !s.pinned[s.number[m]]) support.push_back(s.number[m]);
  });

  if (unknowns > 0) {
    if (!s.analysed) {
      s.analyse();
      // Automatic, 2-D: multigrid where the factor would be dense, as in open space (512^2 with no walls: 39
      // nonzeros of L per unknown, against 12 for rooms and 18 for a maze), if the map is large.
      if (choice_ == HarmonicSolver::Automatic && !decided_) {
        decided_ = true;
        if (unknowns >= kMultigrid2dFrom && s.l_start[unknowns] > kDenseFactor * static_cast<std::int64_t>(unknowns)) {
          automatic_multigrid_ = true;
          if (!trySolveByMultigrid()) solve();  // failed: now the direct solve, analysed afresh
          return;                           // either way `s` is gone

        }
      }
      s.factorize();
    } else {
      s.refactorize(changed, lowerColumn);
    }
    s.solve(support);
  }
  lazy_ = true;
  ++solves_;
}

double HarmonicField::valueAt(std::int64_t k) const {
  if (!lazy_) return u_[k];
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
      for (int a = 0; a < 3; ++a) {
        double sum = 0.0;
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j) {
            // The two corners that differ along axis a, weighted by the other two coordinates.
            int lo[3], hi[3];
            const int other[2] = {i, j};
            for (int b = 0, o = 0; b < 3; ++b) {
              if (b == a) {
                lo[b] = 0;
                hi[b] = 1;
              } else {
                lo[b] = hi[b] = other[o++];
              }
            }
            double w = 1.0;
            for (int b = 0, o = 0; b < 3; ++b)
              if (b != a) w *= other[o++] ? t[b] : 1.0 - t[b];
            sum += w * (corner[hi[0]][hi[1]][hi[2]] - corner[lo[0]][lo[1]][lo[2]]);
          }
        g[a] = sum;
      }
    }
  }
  const double norm = g.norm();
  if (norm > 1e-12) return g / norm;
  // A flat interpolant (a saddle of the interpolation, or a cell beside the goal): climb to the best neighbour.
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
         bytes(s.upper_start) + bytes(s.upper_row) + bytes(s.upper_value) + bytes(s.l_start) + bytes(s.l_row) +
         bytes(s.parent) + bytes(s.column_count) + bytes(s.flag) + bytes(s.pattern) + bytes(s.visited) +
         bytes(s.l_value) + bytes(s.d) + bytes(s.work) + bytes(s.mark) + bytes(s.solution) + bytes(s.ready) +
         bytes(s.path);
}

}  // namespace swirl
