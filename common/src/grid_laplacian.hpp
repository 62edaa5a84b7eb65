#pragma once
// Eq. 13 on a grid, for u = 1 - V: the one place where the Laplacian's matrix is assembled, for both solvers of
// harmonic.cpp. Internal to swirl_core.
//
// The unknowns are the free cells joined to the goal, the goal excepted. Their entries:
//   a free cell's diagonal counts its 2 dim faces, less (with Neumann obstacles, eq. 29) its faces on known obstacles;
//   two face-coupled unknowns: -1;
//   an unknown pinned (found to be an obstacle after the numbering): a decoupled row, diagonal 1 and couplings 0,
//   kept in the pattern as explicit zeros;
//   the outer boundary is Dirichlet (V = 1, u = 0) always; the goal (u = 1) moves to the right-hand side.
// The matrix is a symmetric M-matrix, so its rows are also its columns.

#include "huge_pages.hpp"
#include "multigrid.hpp"

#include "swirl/harmonic.hpp"

#include <cstdint>
#include <vector>

namespace swirl::detail {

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

/// The map a matrix is assembled from.
struct GridMap {
  const GridSpec& grid;
  const std::vector<std::uint8_t>& obstacle;  ///< the known obstacle cells (Gamma'_i)
  std::int64_t goal_cell;
  ObstacleCondition condition;
};

/// number[c] = 0 for the free cells a path of free cells joins to the goal (the goal excepted), else -1.
void markJoinedToTheGoal(const GridMap& map, HugePageVector<int>& number);

/// The rows of the unknowns: unknown i is cell cell_of[i], and number[c] is the unknown of cell c (or -1). Columns
/// ascend in each row; none is pinned. `rhs`, if given, gets the right-hand side (1 for each face on the goal).
void assembleLaplacian(const GridMap& map, const HugePageVector<int>& number,
                       const HugePageVector<std::int64_t>& cell_of, RowMatrix& a, HugePageVector<double>* rhs);

/// The reference path, for reading and for tests: u for every cell (1 at the goal, 0 on obstacles and on cells no
/// path joins to the goal), from this matrix by Eigen's SimplicialLDLT. Its accuracy is absolute, not relative to
/// u's own size, so it is for small maps: the solvers of harmonic.cpp are the ones that keep 1e-300 accurate.
std::vector<double> referenceField(const GridMap& map);

/// Sets the values of row i (and so of column i) for the map and the pins now; the pattern stays.
void refreshRow(const GridMap& map, const HugePageVector<std::int64_t>& cell_of,
                const HugePageVector<std::uint8_t>& pinned, int i, RowMatrix& a);

}  // namespace swirl::detail
