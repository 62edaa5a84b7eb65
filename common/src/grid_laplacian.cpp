#include "grid_laplacian.hpp"

#include <Eigen/SparseCholesky>

#include <array>
#include <stdexcept>
#include <utility>

namespace swirl::detail {
namespace {

double diagonalOf(const GridMap& map, std::int64_t cell, bool pinned) {
  if (pinned) return 1.0;
  double diagonal = 2.0 * map.grid.dimension();
  if (map.condition == ObstacleCondition::Neumann)
    forEachFace(map.grid, cell, [&](std::int64_t m) { diagonal -= m >= 0 && map.obstacle[m] ? 1.0 : 0.0; });
  return diagonal;
}

double couplingOf(bool pinned_i, bool pinned_j) { return pinned_i || pinned_j ? 0.0 : -1.0; }

}  // namespace

void markJoinedToTheGoal(const GridMap& map, HugePageVector<int>& number) {
  number.assign(static_cast<std::size_t>(map.grid.cells()), -1);
  HugePageVector<std::int64_t> queue{map.goal_cell};
  number[map.goal_cell] = 0;
  for (std::size_t head = 0; head < queue.size(); ++head)
    forEachFace(map.grid, queue[head], [&](std::int64_t m) {
      if (m >= 0 && !map.obstacle[m] && number[m] < 0) {
        number[m] = 0;
        queue.push_back(m);
      }
    });
  number[map.goal_cell] = -1;
}

void assembleLaplacian(const GridMap& map, const HugePageVector<int>& number,
                       const HugePageVector<std::int64_t>& cell_of, RowMatrix& a, HugePageVector<double>* rhs) {
  const int unknowns = static_cast<int>(cell_of.size());
  const int faces = 2 * map.grid.dimension();
  a.start.assign(1, 0);
  a.start.reserve(static_cast<std::size_t>(unknowns) + 1);
  a.column.clear();
  a.value.clear();
  a.column.reserve(static_cast<std::size_t>(unknowns) * (faces + 1));
  a.value.reserve(a.column.capacity());
  if (rhs) rhs->assign(static_cast<std::size_t>(unknowns), 0.0);
  for (int i = 0; i < unknowns; ++i) {
    std::array<int, 7> row;
    int entries = 0;
    row[entries++] = i;
    forEachFace(map.grid, cell_of[i], [&](std::int64_t m) {
      if (m < 0) return;  // the outer boundary: u = 0
      if (number[m] >= 0) row[entries++] = number[m];
      else if (m == map.goal_cell && rhs) (*rhs)[i] += 1.0;  // u = 1 at the goal, moved to the right-hand side
    });
    for (int c = 1; c < entries; ++c)  // ascending (insertion sort of at most seven)
      for (int e = c; e > 0 && row[e - 1] > row[e]; --e) std::swap(row[e - 1], row[e]);
    const double diagonal = diagonalOf(map, cell_of[i], false);
    for (int c = 0; c < entries; ++c) {
      a.column.push_back(row[c]);
      a.value.push_back(row[c] == i ? diagonal : couplingOf(false, false));
    }
    a.start.push_back(static_cast<int>(a.column.size()));
  }
}

std::vector<double> referenceField(const GridMap& map) {
  HugePageVector<int> number;
  markJoinedToTheGoal(map, number);
  HugePageVector<std::int64_t> cell_of;
  for (std::int64_t k = 0; k < map.grid.cells(); ++k)
    if (number[k] >= 0) {
      number[k] = static_cast<int>(cell_of.size());
      cell_of.push_back(k);
    }
  RowMatrix a;
  HugePageVector<double> b;
  assembleLaplacian(map, number, cell_of, a, &b);
  const int n = a.rows();
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i)
    for (int q = a.start[i]; q < a.start[i + 1]; ++q) entries.emplace_back(i, a.column[q], a.value[q]);
  Eigen::SparseMatrix<double> matrix(n, n);
  matrix.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(matrix);
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("reference field: the factorization failed");
  const Eigen::VectorXd x = ldlt.solve(Eigen::Map<const Eigen::VectorXd>(b.data(), n));
  std::vector<double> u(static_cast<std::size_t>(map.grid.cells()), 0.0);
  u[map.goal_cell] = 1.0;
  for (int i = 0; i < n; ++i) u[cell_of[i]] = x[i];
  return u;
}

void refreshRow(const GridMap& map, const HugePageVector<std::int64_t>& cell_of,
                const HugePageVector<std::uint8_t>& pinned, int i, RowMatrix& a) {
  for (int q = a.start[i]; q < a.start[i + 1]; ++q) {
    const int j = a.column[q];
    a.value[q] = j == i ? diagonalOf(map, cell_of[i], pinned[i]) : couplingOf(pinned[i], pinned[j]);
  }
}

}  // namespace swirl::detail
