#pragma once
// The harmonic purpose field of eq. 13 on a grid: Laplace's equation with V = 1 on the known obstacle boundary
// Gamma'_i and on the workspace's outer boundary, and V = 0 at the goal C_i.
//
// Numerics: far from the goal in a corridor 1 - V decays like exp(-pi L / w) and underflows when V is stored, so we
// solve for u = 1 - V (u = 1 at the goal, 0 on the boundary). The unknowns are the free cells joined to the goal,
// whose matrix is a symmetric M-matrix. A sparse LDL' (SuiteSparse's LDL) factorizes it in a nested-dissection
// order by grid slices, where walls with doors are small separators; off the diagonal its updates, and in the
// triangular solves all terms, have one sign, so u stays accurate relative to its own size down to about 1e-300. A
// cell pinned by a discovery stays in the pattern as a decoupled row with explicit zeros, so a re-solve recomputes
// only the columns of L that changed (those of the changed cells and their elimination-tree ancestors), until a
// tenth of the unknowns are pinned and the pattern is analysed afresh.
//
// Where the factor would be dense (open space, and 3-D, where its work grows as N^2), large maps are solved by
// conjugate gradients preconditioned by an aggregation multigrid V-cycle, whose linear cost comes with accuracy only
// relative to max u. Peeling restores relative accuracy: the cells below 1e-8 of the largest u are solved again
// with the others as Dirichlet data, eight orders of magnitude a peel. A multigrid field with a trap (a cell with
// no higher neighbour) is not used: the direct solve replaces it. docs/performance.md has the numbers.

#include "swirl/geometry.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace swirl {

/// A regular grid of cells over a box. 2-D grids have nz = 1 and live in the z = 0 plane.
struct GridSpec {
  Vec3 origin = Vec3::Zero();  ///< the lower corner [m]
  double cell = 0.1;           ///< cell size [m]
  int nx = 1, ny = 1, nz = 1;

  /// The grid over [min, max] with cells of `cell` metres (2-D when min.z() == max.z()).
  static GridSpec over(const Vec3& min, const Vec3& max, double cell, int dimension);
  std::int64_t cells() const { return static_cast<std::int64_t>(nx) * ny * nz; }
  int dimension() const { return nz > 1 ? 3 : 2; }
};

/// How the obstacle boundary enters eq. 13 (the proof allows both, eq. 29-30).
enum class ObstacleCondition {
  Dirichlet,  ///< V = 1 on obstacles (u = 0)
  Neumann,    ///< dV/dn = 0 on obstacles: they reflect the field; the outer boundary stays at V = 1
};

/// How eq. 13 is solved (docs/performance.md, "The harmonic field's solver").
enum class HarmonicSolver {
  Automatic,  ///< the direct solve, or multigrid on large maps where the factor would be dense (open space, 3-D)
  Direct,     ///< sparse LDL' with partial refactorization: exact up to rounding, cheap where separators are small
  Multigrid,  ///< multigrid-preconditioned CG with peeling; falls back to the direct solve if its field has a trap
};

class HarmonicField {
 public:
  HarmonicField(const GridSpec& grid, const Vec3& goal, ObstacleCondition condition = ObstacleCondition::Dirichlet);
  ~HarmonicField();
  HarmonicField(HarmonicField&&) noexcept;
  HarmonicField& operator=(HarmonicField&&) noexcept;

  /// Marks the cell containing `point` as known obstacle (Gamma'_i grows, eq. 5). Returns true if it was new.
  /// Points outside the grid, or in the goal cell, are ignored.
  bool markObstacle(const Vec3& point);
  /// Marks every cell whose centre lies in one of the obstacles or within `clearance` of one (the known-map mode;
  /// the clearance grows the obstacles by a body's radius). Returns how many were new.
  int markObstacles(const std::vector<Obstacle>& obstacles, double clearance = 0.0);

  /// Solves eq. 13 for u = 1 - V with the boundary known now. The first call analyses the pattern; later calls
  /// recompute only the changed part of the factor.
  void solve();
  /// Chooses the solver of the next solves (Automatic by default).
  void setSolver(HarmonicSolver choice) { choice_ = choice; }
  /// The solver that produced the last solve's field (Direct or Multigrid), and with multigrid its peels.
  HarmonicSolver lastSolver() const { return last_solver_; }
  int lastPeels() const { return last_peels_; }

  /// u at a cell (0 for obstacle cells and cells no path joins to the goal). After a direct solve the field is
  /// completed as it is read (an entry's first read back-substitutes its elimination-tree path), so reads are
  /// cheap where the agent is and the whole field costs one back substitution; not for two threads at once.
  double u(int ix, int iy, int iz = 0) const;
  bool isObstacle(int ix, int iy, int iz = 0) const;
  /// The unit direction of steepest descent of V (ascent of u) at x, from the bilinear (2-D) or trilinear (3-D)
  /// interpolant of u; where that gradient vanishes, towards the neighbouring cell with the largest u.
  /// Zero where no path leads to the goal.
  Vec3 direction(const Vec3& x) const;

  const GridSpec& grid() const { return grid_; }
  const Vec3& goal() const { return goal_; }
  int solves() const { return solves_; }
  /// Bytes held for the map, the matrix and its factor.
  std::size_t memoryBytes() const;

  /// The cell containing x, clamped to the grid.
  void cellOf(const Vec3& x, int& ix, int& iy, int& iz) const;
  std::int64_t index(int ix, int iy, int iz) const { return (static_cast<std::int64_t>(iz) * grid_.ny + iy) * grid_.nx + ix; }

 private:
  struct Solver;
  /// The numerics alone: u_ by multigrid-preconditioned CG and peeling. False when the field has a trap.
  bool computeMultigridField();
  /// u at cell k: from u_ after a multigrid solve; after a direct solve, back-substituted when first read.
  double valueAt(std::int64_t k) const;
  Vec3 towardsBestNeighbour(const Vec3& x) const;
  /// computeMultigridField(), then the bookkeeping: on success its field is the current one; in Automatic mode a
  /// failure, or too many peels, sends the later solves to the direct solver. False when it failed.
  bool trySolveByMultigrid();
  /// The sparse LDL' solve, refactorizing only what a discovery changed.
  void solveDirect();
  std::vector<int> updateDirectMatrix();

  /// Which solver Automatic uses: chosen once, from the map (decidePlan), and left for the direct solver if
  /// multigrid fails or needs many peels.
  enum class Plan { Undecided, Direct, Multigrid };
  Plan decidePlan();
  /// Where u is read from: u_ (a multigrid field, or zeros before the first solve), or the direct solver's
  /// solution, completed as it is read.
  enum class FieldStore { Grid, DirectSolution };

  GridSpec grid_;
  Vec3 goal_;
  ObstacleCondition condition_;
  std::int64_t goal_cell_;
  std::vector<std::uint8_t> obstacle_;
  std::vector<double> u_;  ///< the field of a multigrid solve
  FieldStore store_ = FieldStore::Grid;
  std::unique_ptr<Solver> solver_;
  std::vector<std::int64_t> discovered_;  ///< cells marked since the last solve
  std::int64_t obstacle_count_ = 0;
  int solves_ = 0;
  HarmonicSolver choice_ = HarmonicSolver::Automatic;
  Plan plan_ = Plan::Undecided;
  HarmonicSolver last_solver_ = HarmonicSolver::Direct;
  int last_peels_ = 0;
};

}  // namespace swirl
