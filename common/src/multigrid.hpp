#pragma once
// The harmonic field's iterative solver for open and 3-D maps: conjugate gradients preconditioned by an aggregation
// multigrid V-cycle on the grid, with "peeling" for accuracy relative to u's own size. Internal to swirl_core
// (harmonic.cpp); docs/design.md explains the choices.

#include <array>
#include <cstdint>
#include <vector>

#include "huge_pages.hpp"

namespace swirl::detail {

/// A square sparse matrix in compressed rows with ascending columns.
struct RowMatrix {
  HugePageVector<int> start{0}, column;
  HugePageVector<double> value;
  int rows() const { return static_cast<int>(start.size()) - 1; }
};

/// A symmetric positive definite M-matrix over some cells of a grid (face couplings only): unknown i is the cell
/// cell[i] of the nx x ny x nz grid `size`, with cell[] ascending.
struct GridProblem {
  std::array<int, 3> size{1, 1, 1};
  HugePageVector<std::int64_t> cell;
  RowMatrix a;
};

struct PeelingStats {
  int peels = 0;  ///< solves, each over the cells the ones before left below their threshold
};

/// Solves a u = b (b >= 0, so u >= 0) to accuracy relative to each u_i's own size, not only to max u:
///  1. multigrid-preconditioned CG to the rounding floor, an accuracy absolute, not relative to u_i;
///  2. the cells with u_i >= 1e-8 max u are kept (in the bench, relative errors stayed below 1e-9);
///  3. the others are solved again with the kept values as Dirichlet data (the restriction of the exact solution
///     solves that smaller problem, and b >= 0 makes its error relative to the data's);
///  so each peel reaches eight more orders of magnitude. Cells no kept cell reaches get 0, as do cells below about
/// 1e-290. Returns false after `max_peels` without finishing.
bool solveByPeeling(const GridProblem& problem, const HugePageVector<double>& b, HugePageVector<double>& u, int max_peels,
                    PeelingStats* stats);

}  // namespace swirl::detail
