#include "swirl/harmonic.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

namespace swirl {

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

struct HarmonicField::Solver {
  Eigen::SparseMatrix<double> matrix;
  // The unknowns are the free cells joined to the goal, so walls split the graph and a room's door is a small
  // separator. On those, AMD orders a 512^2 rooms map in a tenth of METIS's time with as little fill
  // (docs/performance.md).
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  std::vector<int> number;  ///< the unknown of each cell in the analysed pattern, or -1
  int unknowns = 0;
  bool analysed = false;
};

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

void HarmonicField::solve() {
  const std::int64_t n = grid_.cells();
  const int dim = grid_.dimension();
  const int nx = grid_.nx, ny = grid_.ny, nz = grid_.nz;
  // Only the free cells a path joins to the goal are unknowns; every other cell is pinned (u = 0, or 1 at the goal).
  std::vector<std::uint8_t> reach(static_cast<std::size_t>(n), 0);
  std::deque<std::int64_t> queue{goal_cell_};
  reach[goal_cell_] = 1;
  const auto neighbours = [&](std::int64_t k, auto&& visit) {
    const int ix = static_cast<int>(k % nx), iy = static_cast<int>((k / nx) % ny), iz = static_cast<int>(k / (static_cast<std::int64_t>(nx) * ny));
    if (ix > 0) visit(k - 1, true); else visit(-1, false);
    if (ix < nx - 1) visit(k + 1, true); else visit(-1, false);
    if (iy > 0) visit(k - nx, true); else visit(-1, false);
    if (iy < ny - 1) visit(k + nx, true); else visit(-1, false);
    if (dim == 3) {
      const std::int64_t layer = static_cast<std::int64_t>(nx) * ny;
      if (iz > 0) visit(k - layer, true); else visit(-1, false);
      if (iz < nz - 1) visit(k + layer, true); else visit(-1, false);
    }
  };
  while (!queue.empty()) {
    const std::int64_t k = queue.front();
    queue.pop_front();
    neighbours(k, [&](std::int64_t m, bool inside) {
      if (inside && !obstacle_[m] && !reach[m]) {
        reach[m] = 1;
        queue.push_back(m);
      }
    });
  }

  // The unknowns are numbered once per analysis. A discovery only pins cells (the reachable set shrinks), and a
  // pinned cell keeps its place in the pattern as a decoupled row with explicit zeros, so only the numeric
  // factorization is redone. Once a tenth of the unknowns are pinned, a fresh analysis drops them from the pattern.
  Solver& s = *solver_;
  std::int64_t pinned = 0;
  bool renumber = !s.analysed;
  for (std::int64_t k = 0; k < n && !renumber; ++k) {
    const bool unknown = reach[k] && k != goal_cell_;
    if (unknown && s.number[k] < 0) renumber = true;  // cannot happen while obstacles are only added
    pinned += !unknown && s.number[k] >= 0;
  }
  if (renumber || pinned * 10 > s.unknowns) {
    s.number.assign(static_cast<std::size_t>(n), -1);
    s.unknowns = 0;
    for (std::int64_t k = 0; k < n; ++k)
      if (reach[k] && k != goal_cell_) s.number[k] = s.unknowns++;
    s.analysed = false;
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(s.unknowns) * (dim == 3 ? 4 : 3));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(s.unknowns);
  for (std::int64_t k = 0; k < n; ++k) {
    const int i = s.number[k];
    if (i < 0) continue;
    if (!reach[k] || k == goal_cell_) {  // pinned since the analysis: u = 0
      entries.emplace_back(i, i, 1.0);
      neighbours(k, [&](std::int64_t m, bool inside) {
        if (inside && s.number[m] > i) entries.emplace_back(s.number[m], i, 0.0);
      });
      continue;
    }
    double diagonal = 0.0;
    neighbours(k, [&](std::int64_t m, bool inside) {
      // Outside the grid is the outer boundary, V = 1 (u = 0): Dirichlet always.
      if (!inside) {
        diagonal += 1.0;
        return;
      }
      const int j = s.number[m];
      if (obstacle_[m]) {
        if (condition_ == ObstacleCondition::Dirichlet) diagonal += 1.0;  // u = 0 there
      } else {
        diagonal += 1.0;
        if (m == goal_cell_) rhs[i] += 1.0;  // u = 1 at the goal, moved to the right-hand side
      }
      // Numbering follows cell order, so j > i is the lower triangle; a pinned neighbour is an explicit zero.
      if (j > i) entries.emplace_back(j, i, reach[m] && !obstacle_[m] ? -1.0 : 0.0);
    });
    entries.emplace_back(i, i, diagonal);
  }
  s.matrix.resize(s.unknowns, s.unknowns);
  s.matrix.setFromTriplets(entries.begin(), entries.end());  // lower triangle; explicit zeros stay
  std::fill(u_.begin(), u_.end(), 0.0);
  u_[goal_cell_] = 1.0;
  if (s.unknowns > 0) {
    if (!s.analysed) {
      s.ldlt.analyzePattern(s.matrix);
      s.analysed = true;
    }
    s.ldlt.factorize(s.matrix);
    if (s.ldlt.info() != Eigen::Success) throw std::runtime_error("harmonic field: factorization failed");
    const Eigen::VectorXd u = s.ldlt.solve(rhs);
    for (std::int64_t k = 0; k < n; ++k)
      if (s.number[k] >= 0 && reach[k] && k != goal_cell_) u_[k] = std::max(0.0, u[s.number[k]]);
  }
  ++solves_;
}

double HarmonicField::u(int ix, int iy, int iz) const { return u_[index(ix, iy, iz)]; }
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
        corner[i][j][k] = u_[index(ix, iy, iz)];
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
  double best = u_[index(ix, iy, iz)];
  Vec3 to = Vec3::Zero();
  for (int dz = (dim == 3 ? -1 : 0); dz <= (dim == 3 ? 1 : 0); ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = ix + dx, jy = iy + dy, jz = iz + dz;
        if (jx < 0 || jy < 0 || jz < 0 || jx >= grid_.nx || jy >= grid_.ny || jz >= grid_.nz) continue;
        const double v = u_[index(jx, jy, jz)];
        if (v > best) {
          best = v;
          to = grid_.origin + grid_.cell * Vec3(jx + 0.5, jy + 0.5, jz + 0.5) - x;
          if (dim == 2) to.z() = 0.0;
        }
      }
  return to.norm() > 0.0 ? Vec3(to.normalized()) : Vec3(Vec3::Zero());
}

std::size_t HarmonicField::memoryBytes() const {
  std::size_t bytes = obstacle_.size() + u_.size() * sizeof(double);
  const Solver& s = *solver_;
  bytes += s.number.size() * sizeof(int) + static_cast<std::size_t>(s.matrix.nonZeros()) * (sizeof(double) + sizeof(int));
  if (s.analysed) bytes += static_cast<std::size_t>(s.ldlt.matrixL().nestedExpression().nonZeros()) * (sizeof(double) + sizeof(int));
  return bytes;
}

}  // namespace swirl
