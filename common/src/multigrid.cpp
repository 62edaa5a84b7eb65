#include "multigrid.hpp"

#include <suitesparse/amd.h>
extern "C" {
#include <suitesparse/ldl.h>
}

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <stdexcept>

namespace swirl::detail {
namespace {

/// Levels with at most this many unknowns are solved directly (LDL' in AMD order).
constexpr int kCoarsest = 2000;
/// A peel keeps the cells with u >= kKeep * its largest u.
constexpr double kKeep = 1e-8;

double dot(const Big<double>& a, const Big<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

RowMatrix transposed(const RowMatrix& m, int columns) {
  RowMatrix t;
  t.start.assign(static_cast<std::size_t>(columns) + 1, 0);
  for (const int c : m.column) ++t.start[c + 1];
  for (int c = 0; c < columns; ++c) t.start[c + 1] += t.start[c];
  t.column.resize(m.column.size());
  t.value.resize(m.value.size());
  Big<int> at(t.start.begin(), t.start.end() - 1);
  for (int r = 0; r < m.rows(); ++r)
    for (int q = m.start[r]; q < m.start[r + 1]; ++q) {
      const int p = at[m.column[q]]++;
      t.column[p] = r;
      t.value[p] = m.value[q];
    }
  return t;
}

/// x y with a dense accumulator per row; exact zeros of x are skipped. `columns`: y's column count.
RowMatrix product(const RowMatrix& x, const RowMatrix& y, int columns) {
  RowMatrix z;
  z.start.reserve(static_cast<std::size_t>(x.rows()) + 1);
  z.column.reserve(x.column.size() * 2);
  z.value.reserve(x.column.size() * 2);
  Big<double> sum(columns, 0.0);
  Big<char> seen(columns, 0);
  std::vector<int> touched;
  for (int i = 0; i < x.rows(); ++i) {
    touched.clear();
    for (int q = x.start[i]; q < x.start[i + 1]; ++q) {
      const double xv = x.value[q];
      if (xv == 0.0) continue;
      const int k = x.column[q];
      for (int t = y.start[k]; t < y.start[k + 1]; ++t) {
        const int j = y.column[t];
        if (!seen[j]) {
          seen[j] = 1;
          touched.push_back(j);
        }
        sum[j] += xv * y.value[t];
      }
    }
    std::sort(touched.begin(), touched.end());
    for (const int j : touched) {
      z.column.push_back(j);
      z.value.push_back(sum[j]);
      sum[j] = 0.0;
      seen[j] = 0;
    }
    z.start.push_back(static_cast<int>(z.column.size()));
  }
  return z;
}

/// One level: its grid, its matrix, and the interpolation from the next coarser level. The finest level's cells
/// and matrix are the problem's own (not copied). The cycles are memory-bound, so after the setup the finest level
/// keeps its couplings (all -1) as neighbour lists alone, and the interpolation's weights (products of 3/4 and 1/4,
/// exact) are floats; the restriction is applied through the interpolation, as its transpose.
struct Level {
  std::array<int, 3> size{1, 1, 1};
  Big<std::int64_t> own_cell;
  RowMatrix own_a;
  const Big<std::int64_t>* cell = &own_cell;
  const RowMatrix* a = &own_a;
  Big<double> diagonal, inverse_diagonal;
  bool unit = false;  ///< every coupling is -1, kept in neighbour_start / neighbour
  Big<int> neighbour_start, neighbour;
  RowMatrix interpolation;  ///< for the setup: rows are this level's unknowns, columns the coarser level's
  RowMatrix restriction;    ///< for the setup: its transpose
  Big<int> weight_start, weight_column;
  Big<float> weight;  ///< the interpolation for the cycles
  Big<double> x, b, r;

  int rows() const { return a->rows(); }

  void prepare() {
    const int n = rows();
    diagonal.assign(n, 0.0);
    inverse_diagonal.assign(n, 0.0);
    unit = true;
    for (int i = 0; i < n; ++i)
      for (int q = a->start[i]; q < a->start[i + 1]; ++q) {
        if (a->column[q] == i) {
          diagonal[i] = a->value[q];
          inverse_diagonal[i] = 1.0 / a->value[q];
        } else if (a->value[q] != -1.0) {
          unit = false;
        }
      }
    if (unit) {
      neighbour_start.assign(1, 0);
      neighbour_start.reserve(static_cast<std::size_t>(n) + 1);
      neighbour.reserve(a->column.size());
      for (int i = 0; i < n; ++i) {
        for (int q = a->start[i]; q < a->start[i + 1]; ++q)
          if (a->column[q] != i) neighbour.push_back(a->column[q]);
        neighbour_start.push_back(static_cast<int>(neighbour.size()));
      }
    }
    weight_start.assign(interpolation.start.begin(), interpolation.start.end());
    weight_column.assign(interpolation.column.begin(), interpolation.column.end());
    weight.assign(interpolation.value.begin(), interpolation.value.end());
    interpolation = RowMatrix{};
    restriction = RowMatrix{};
    x.assign(n, 0.0);
    b.assign(n, 0.0);
    r.assign(n, 0.0);
  }

  /// y = a x.
  void multiply(const Big<double>& in, Big<double>& out) const {
    const int n = rows();
    if (unit) {
      for (int i = 0; i < n; ++i) {
        double s = diagonal[i] * in[i];
        for (int q = neighbour_start[i]; q < neighbour_start[i + 1]; ++q) s -= in[neighbour[q]];
        out[i] = s;
      }
      return;
    }
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int q = a->start[i]; q < a->start[i + 1]; ++q) s += a->value[q] * in[a->column[q]];
      out[i] = s;
    }
  }

  /// Gauss-Seidel on a x = b, forward or backward (a pair of them is a symmetric smoother).
  void smooth(bool forward) {
    const int n = rows();
    if (unit) {
      for (int k = 0; k < n; ++k) {
        const int i = forward ? k : n - 1 - k;
        double s = b[i];
        for (int q = neighbour_start[i]; q < neighbour_start[i + 1]; ++q) s += x[neighbour[q]];
        x[i] = s * inverse_diagonal[i];
      }
      return;
    }
    const int* const start = a->start.data();
    const int* const column = a->column.data();
    const double* const value = a->value.data();
    for (int k = 0; k < n; ++k) {
      const int i = forward ? k : n - 1 - k;
      double s = b[i];
      for (int q = start[i]; q < start[i + 1]; ++q) s -= value[q] * x[column[q]];
      x[i] += s * inverse_diagonal[i];
    }
  }

  void residual() {
    multiply(x, r);
    for (int i = 0; i < rows(); ++i) r[i] = b[i] - r[i];
  }
};

/// The coarser level of `fine`: cell (X, Y, Z) joins the fine cells (2X..2X+1, ...). Interpolation is cell-centred
/// (bi/tri)linear: weights 3/4 and 1/4 per axis from the parent and the coarse neighbour on the fine cell's side.
/// A neighbour is used only if the fine cell is coupled to its own neighbour on that side, so a wall one cell thick
/// does not let the correction leak across. The coarse matrix is the Galerkin product R A P.
Level coarsen(Level& fine) {
  const int dim = fine.size[2] > 1 ? 3 : 2;
  Level coarse;
  for (int a = 0; a < 3; ++a) coarse.size[a] = a < dim ? (fine.size[a] + 1) / 2 : 1;
  const std::int64_t fine_stride[3] = {1, fine.size[0], static_cast<std::int64_t>(fine.size[0]) * fine.size[1]};
  const std::int64_t coarse_stride[3] = {1, coarse.size[0], static_cast<std::int64_t>(coarse.size[0]) * coarse.size[1]};
  const std::int64_t coarse_cells = coarse_stride[2] * coarse.size[2];
  Big<int> number(static_cast<std::size_t>(coarse_cells), -1);
  const int n = fine.a->rows();
  Big<std::int64_t> parent(n);
  Big<std::array<int, 3>> at(n);
  for (int i = 0; i < n; ++i) {
    const std::int64_t c = (*fine.cell)[i];
    at[i] = {static_cast<int>(c % fine.size[0]), static_cast<int>((c / fine.size[0]) % fine.size[1]),
             static_cast<int>(c / fine_stride[2])};
    parent[i] = (at[i][2] / 2) * coarse_stride[2] + (at[i][1] / 2) * coarse_stride[1] + at[i][0] / 2;
    number[parent[i]] = 0;
  }
  for (std::int64_t c = 0; c < coarse_cells; ++c)
    if (number[c] == 0) {
      number[c] = static_cast<int>(coarse.own_cell.size());
      coarse.own_cell.push_back(c);
    }
  const int m = static_cast<int>(coarse.own_cell.size());

  RowMatrix& p = fine.interpolation;
  p = RowMatrix{};
  p.start.reserve(static_cast<std::size_t>(n) + 1);
  p.column.reserve(static_cast<std::size_t>(n) << dim);
  p.value.reserve(static_cast<std::size_t>(n) << dim);
  for (int i = 0; i < n; ++i) {
    bool coupled[3] = {false, false, false};  // to the fine neighbour on the cell's side, per axis
    int side[3];
    for (int a = 0; a < dim; ++a) side[a] = at[i][a] % 2 ? 1 : -1;
    for (int q = fine.a->start[i]; q < fine.a->start[i + 1]; ++q) {
      if (fine.a->value[q] == 0.0) continue;
      const std::int64_t d = (*fine.cell)[fine.a->column[q]] - (*fine.cell)[i];
      for (int a = 0; a < dim; ++a)
        if (d == side[a] * fine_stride[a]) coupled[a] = true;
    }
    int entries = 0;
    std::array<std::pair<int, double>, 8> row;
    for (int o = 0; o < (1 << dim); ++o) {
      std::int64_t c = parent[i];
      double w = 1.0;
      bool ok = true;
      for (int a = 0; a < dim && ok; ++a) {
        if (o >> a & 1) {
          const int X = at[i][a] / 2 + side[a];
          ok = coupled[a] && X >= 0 && X < coarse.size[a];
          c += side[a] * coarse_stride[a];
          w *= 0.25;
        } else {
          w *= 0.75;
        }
      }
      if (ok && number[c] >= 0) row[entries++] = {number[c], w};
    }
    for (int e = 1; e < entries; ++e)  // ascending columns (insertion sort of at most eight)
      for (int f = e; f > 0 && row[f - 1].first > row[f].first; --f) std::swap(row[f - 1], row[f]);
    for (int e = 0; e < entries; ++e) {
      p.column.push_back(row[e].first);
      p.value.push_back(row[e].second);
    }
    p.start.push_back(static_cast<int>(p.column.size()));
  }
  fine.restriction = transposed(p, m);

  // Galerkin: R (A P), each product row by row with a dense accumulator (a third of the work of the triple sum in
  // 3-D, where rows of R hold 64 entries).
  coarse.own_a = product(fine.restriction, product(*fine.a, p, m), m);
  return coarse;
}

/// LDL' of the coarsest level, in AMD order.
struct DirectSolve {
  int n = 0;
  Big<int> lp, parent, lnz, flag, li, pattern, perm, inverse;
  Big<double> lx, d, y;

  explicit DirectSolve(const RowMatrix& a) : n(a.rows()) {
    perm.resize(n);
    inverse.resize(n);
    if (n > 0 && amd_order(n, a.start.data(), a.column.data(), perm.data(), nullptr, nullptr) < AMD_OK)
      for (int i = 0; i < n; ++i) perm[i] = i;
    lp.assign(static_cast<std::size_t>(n) + 1, 0);
    parent.assign(n, 0);
    lnz.assign(n, 0);
    flag.assign(n, 0);
    ldl_symbolic(n, const_cast<int*>(a.start.data()), const_cast<int*>(a.column.data()), lp.data(), parent.data(),
                 lnz.data(), flag.data(), perm.data(), inverse.data());
    li.assign(static_cast<std::size_t>(lp[n]), 0);
    lx.assign(static_cast<std::size_t>(lp[n]), 0.0);
    d.assign(n, 0.0);
    y.assign(n, 0.0);
    pattern.assign(n, 0);
    if (ldl_numeric(n, const_cast<int*>(a.start.data()), const_cast<int*>(a.column.data()),
                    const_cast<double*>(a.value.data()), lp.data(), parent.data(), lnz.data(), li.data(), lx.data(),
                    d.data(), y.data(), pattern.data(), flag.data(), perm.data(), inverse.data()) != n)
      throw std::runtime_error("multigrid: the coarsest level is singular");
  }

  void solve(const Big<double>& b, Big<double>& x) {
    if (n == 0) return;
    ldl_perm(n, y.data(), const_cast<double*>(b.data()), perm.data());
    ldl_lsolve(n, y.data(), lp.data(), li.data(), lx.data());
    ldl_dsolve(n, y.data(), d.data());
    ldl_ltsolve(n, y.data(), lp.data(), li.data(), lx.data());
    ldl_permt(n, x.data(), y.data(), perm.data());
  }
};

class Multigrid {
 public:
  /// Keeps references to the problem's cells and matrix.
  explicit Multigrid(const GridProblem& problem) {
    levels_.emplace_back();
    levels_[0].size = problem.size;
    levels_[0].cell = &problem.cell;
    levels_[0].a = &problem.a;
    while (levels_.back().a->rows() > kCoarsest) {
      Level next = coarsen(levels_.back());
      if (next.own_a.rows() * 5 > levels_.back().a->rows() * 4) break;  // it no longer shrinks
      levels_.push_back(std::move(next));
      levels_.back().cell = &levels_.back().own_cell;  // the moved-from level's were its own
      levels_.back().a = &levels_.back().own_a;
    }
    levels_.back().interpolation = RowMatrix{};
    for (Level& l : levels_) l.prepare();
    direct_ = std::make_unique<DirectSolve>(*levels_.back().a);
  }

  int levels() const { return static_cast<int>(levels_.size()); }

  /// Conjugate gradients on a x = b from x, preconditioned by one V-cycle. Runs to the rounding floor: until the
  /// residual falls below 1e-16 |b| or stops falling (less than a factor 3 in three iterations). Returns iterations.
  int solve(const Big<double>& b, Big<double>& x, int max_iterations) {
    const int n = levels_[0].a->rows();
    Big<double> r(n), z(n), p(n), q(n);
    multiply(x, q);
    for (int i = 0; i < n; ++i) r[i] = b[i] - q[i];
    const double b_norm = std::sqrt(dot(b, b));
    if (b_norm == 0.0) {
      std::fill(x.begin(), x.end(), 0.0);
      return 0;
    }
    precondition(r, z);
    p = z;
    double rz = dot(r, z);
    std::vector<double> history{std::sqrt(dot(r, r))};
    int it = 0;
    while (it < max_iterations) {
      multiply(p, q);
      const double pq = dot(p, q);
      if (!(pq > 0.0)) break;
      const double alpha = rz / pq;
      for (int i = 0; i < n; ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
      }
      ++it;
      const double norm = std::sqrt(dot(r, r));
      history.push_back(norm);
      if (norm <= 1e-16 * b_norm) break;
      if (it >= 3 && norm > history[history.size() - 4] / 3.0) break;
      precondition(r, z);
      const double rz_next = dot(r, z);
      const double beta = rz_next / rz;
      rz = rz_next;
      for (int i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    }
    return it;
  }

 private:
  void multiply(const Big<double>& x, Big<double>& y) const { levels_[0].multiply(x, y); }

  void precondition(const Big<double>& r, Big<double>& z) {
    levels_[0].b = r;
    cycle(0);
    z = levels_[0].x;
  }

  /// One V-cycle on level l's b from x = 0: forward Gauss-Seidel, the coarse correction, backward Gauss-Seidel.
  void cycle(std::size_t l) {
    Level& here = levels_[l];
    std::fill(here.x.begin(), here.x.end(), 0.0);
    if (l + 1 == levels_.size()) {
      direct_->solve(here.b, here.x);
      return;
    }
    here.smooth(true);
    here.residual();
    Level& below = levels_[l + 1];
    std::fill(below.b.begin(), below.b.end(), 0.0);
    for (int i = 0; i < here.rows(); ++i) {
      const double ri = here.r[i];
      for (int q = here.weight_start[i]; q < here.weight_start[i + 1]; ++q)
        below.b[here.weight_column[q]] += here.weight[q] * ri;
    }
    cycle(l + 1);
    for (int i = 0; i < here.rows(); ++i) {
      double s = 0.0;
      for (int q = here.weight_start[i]; q < here.weight_start[i + 1]; ++q)
        s += here.weight[q] * below.x[here.weight_column[q]];
      here.x[i] += s;
    }
    here.smooth(false);
  }

  std::deque<Level> levels_;  // a deque: levels keep their addresses
  std::unique_ptr<DirectSolve> direct_;
};

}  // namespace

bool solveByPeeling(const GridProblem& problem, const Big<double>& b, Big<double>& u, int max_peels,
                    PeelingStats* stats) {
  const int n = problem.a.rows();
  u.assign(n, 0.0);
  PeelingStats local;
  PeelingStats& st = stats ? *stats : local;
  st = PeelingStats{};
  GridProblem later;       // the problem of a peel after the first
  const GridProblem* part = &problem;
  Big<double> later_data;  // its right-hand side
  const Big<double>* data = &b;
  Big<int> global(n);      // the part's unknowns' numbers in `problem`
  for (int i = 0; i < n; ++i) global[i] = i;
  Big<std::uint8_t> kept(n, 0);
  while (part->a.rows() > 0) {
    if (st.peels == max_peels) return false;
    Multigrid mg(*part);
    if (st.peels == 0) st.levels = mg.levels();
    Big<double> x(part->a.rows(), 0.0);
    // Solved for data scaled to a largest value of 1: conjugate gradients square their vectors' entries, which
    // underflow below 1e-154.
    const double scale = *std::max_element(data->begin(), data->end());
    if (!(scale > 0.0)) break;
    Big<double> scaled(data->size());
    for (std::size_t i = 0; i < scaled.size(); ++i) scaled[i] = (*data)[i] / scale;
    st.iterations += mg.solve(scaled, x, 200);
    for (double& v : x) v *= scale;
    ++st.peels;
    const double largest = *std::max_element(x.begin(), x.end());
    if (!(largest > 1e-290)) break;  // what is left is below what doubles keep (or has no source): 0
    const double keep = kKeep * largest;
    for (int i = 0; i < part->a.rows(); ++i)
      if (x[i] >= keep) {
        u[global[i]] = x[i];
        kept[global[i]] = 1;
      }
    // The rest, with the kept values as data: b_i = -sum of a_ij u_j over kept j. Only cells joined to that data
    // through the rest are unknowns of the next peel; the others have no source and stay 0.
    Big<int> local_of(n, -1);
    Big<double> next_data;
    Big<int> next_global, queue;
    Big<std::uint8_t> queued(n, 0);
    for (int i = 0; i < part->a.rows(); ++i) {
      const int g = global[i];
      if (kept[g]) continue;
      double s = 0.0;
      for (int q = problem.a.start[g]; q < problem.a.start[g + 1]; ++q)
        if (kept[problem.a.column[q]]) s -= problem.a.value[q] * u[problem.a.column[q]];
      if (s > 0.0) {
        queued[g] = 1;
        queue.push_back(g);
      }
    }
    for (std::size_t h = 0; h < queue.size(); ++h) {
      const int g = queue[h];
      for (int q = problem.a.start[g]; q < problem.a.start[g + 1]; ++q) {
        const int j = problem.a.column[q];
        if (!kept[j] && !queued[j] && problem.a.value[q] != 0.0) {
          queued[j] = 1;
          queue.push_back(j);
        }
      }
    }
    std::sort(queue.begin(), queue.end());
    GridProblem next;
    next.size = problem.size;
    for (const int g : queue) {
      local_of[g] = static_cast<int>(next_global.size());
      next_global.push_back(g);
      next.cell.push_back(problem.cell[g]);
    }
    for (const int g : queue) {
      double s = 0.0;
      for (int q = problem.a.start[g]; q < problem.a.start[g + 1]; ++q) {
        const int j = problem.a.column[q];
        if (kept[j]) {
          s -= problem.a.value[q] * u[j];
        } else if (local_of[j] >= 0) {
          next.a.column.push_back(local_of[j]);
          next.a.value.push_back(problem.a.value[q]);
        }
      }
      next.a.start.push_back(static_cast<int>(next.a.column.size()));
      next_data.push_back(s);
    }
    later = std::move(next);
    later_data = std::move(next_data);
    part = &later;
    data = &later_data;
    global = std::move(next_global);
  }
  return true;
}

}  // namespace swirl::detail
