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
/// Peels with at most this many unknowns are solved directly.
constexpr int kDirectPeel = kCoarsest;
/// A peel keeps the cells with u >= kKeep * its largest u.
constexpr double kKeep = 1e-8;

/// One level on its grid (or a box of it), padded by a layer of cells that are never unknowns, so a stencil needs
/// no edge tests. The matrix is a 5-point (7-point) stencil with per-face couplings: d[c] on the diagonal, and
/// cx[c], cy[c], cz[c] the couplings of cell c with c + 1, c + w, c + l (0 unless both are unknowns). Off the
/// unknowns everything is 0, so the matrix-vector product runs over all cells without tests. Coarser levels
/// aggregate 2 x 2 (x 2) cells: piecewise-constant interpolation, whose Galerkin product keeps the stencil's shape
/// (the couplings inside an aggregate add to its diagonal, those across a face to the coarse face's).
struct Level {
  int dim = 2;
  std::array<int, 3> size{1, 1, 1};                           ///< unpadded
  std::int64_t w = 0, l = 0, total = 0, first = 0, last = 0;  ///< padded strides, cells, the stencil's range
  HugePageVector<std::int64_t> member;  ///< the unknowns' padded cells, ascending
  HugePageVector<std::int64_t> parent;  ///< each unknown's aggregate: a padded cell of the next level
  HugePageVector<double> d, inverse_d, cx, cy, cz, x, b, r;
  /// Few unknowns in a large box (a later peel's far cells, spread over the grid): the stencils then run over the
  /// unknowns, split by colour, instead of over every cell.
  bool sparse = false;
  HugePageVector<std::int64_t> red, black;
  /// Every coupling of two unknowns is -1 (the finest level of a harmonic field's problem): the stencils then read
  /// no couplings, only x, which is 0 off the unknowns. They are memory-bound, and this halves what they read.
  bool unit = false;

  /// f(c) for every cell the stencils cover: the unknowns if sparse, else the whole range.
  template <class F>
  void forEach(F&& f) const {
    if (sparse) {
      for (const std::int64_t c : member) f(c);
    } else {
      for (std::int64_t c = first; c < last; ++c) f(c);
    }
  }
  void zero(HugePageVector<double>& v) const {
    if (sparse) {
      for (const std::int64_t c : member) v[c] = 0.0;
    } else {
      std::fill(v.begin(), v.end(), 0.0);
    }
  }

  void shape(int dimension, const std::array<int, 3>& s) {
    dim = dimension;
    size = s;
    w = size[0] + 2;
    l = w * (size[1] + 2);
    total = dim == 3 ? l * (size[2] + 2) : l;
    first = dim == 3 ? l : w;
    last = total - first;
    for (HugePageVector<double>* v : {&d, &inverse_d, &cx, &cy, &cz, &x, &b, &r}) v->assign(static_cast<std::size_t>(total), 0.0);
  }
  std::int64_t padded(int px, int py, int pz) const { return (dim == 3 ? (pz + 1) * l : 0) + (py + 1) * w + px + 1; }

  /// (a v) at cell c (0 off the unknowns); v must be 0 off the unknowns. kUnit: the couplings are all -1 (`unit`).
  template <bool kUnit>
  double applied(const double* v, std::int64_t c) const {
    if constexpr (kUnit) {
      double s = v[c + 1] + v[c - 1] + v[c + w] + v[c - w];
      if (dim == 3) s += v[c + l] + v[c - l];
      return d[c] != 0.0 ? d[c] * v[c] - s : 0.0;
    } else {
      double s = d[c] * v[c] + cx[c] * v[c + 1] + cx[c - 1] * v[c - 1] + cy[c] * v[c + w] + cy[c - w] * v[c - w];
      if (dim == 3) s += cz[c] * v[c + l] + cz[c - l] * v[c - l];
      return s;
    }
  }

  /// out = a in, over every cell; `in` must be 0 off the unknowns.
  void multiply(const HugePageVector<double>& in, HugePageVector<double>& out) const {
    const double* const v = in.data();
    if (unit) {
      forEach([&](std::int64_t c) { out[c] = applied<true>(v, c); });
    } else {
      forEach([&](std::int64_t c) { out[c] = applied<false>(v, c); });
    }
  }

  /// Red-black Gauss-Seidel on a x = b: red cells then black ones (forward), or black then red (backward); the
  /// pair is a symmetric smoother. A colour's cells depend only on the other colour's, so a sweep has no chain of
  /// dependent updates. Off the unknowns inverse_d is 0, so x stays 0 there.
  /// `from_zero`: x is taken as 0 on entry, whatever it holds (the first sweep of a V-cycle), so its first colour
  /// is b / d and nothing needs clearing first. Either colour's pass writes every cell of its colour (0 off the
  /// unknowns), and a cell's neighbours are all of the other colour.
  void smooth(bool forward, bool from_zero = false) {
    const auto start = [&](std::int64_t c) { x[c] = b[c] * inverse_d[c]; };
    if (unit) {
      const auto update = [&](std::int64_t c) {
        double s = b[c] + x[c + 1] + x[c - 1] + x[c + w] + x[c - w];
        if (dim == 3) s += x[c + l] + x[c - l];
        x[c] = s * inverse_d[c];
      };
      from_zero ? sweep(forward, start, update) : sweep(forward, update, update);
    } else {
      const auto update = [&](std::int64_t c) {
        double s = b[c] - cx[c] * x[c + 1] - cx[c - 1] * x[c - 1] - cy[c] * x[c + w] - cy[c - w] * x[c - w];
        if (dim == 3) s -= cz[c] * x[c + l] + cz[c - l] * x[c - l];
        x[c] = s * inverse_d[c];
      };
      from_zero ? sweep(forward, start, update) : sweep(forward, update, update);
    }
  }

  /// One colour's cells by `opening`, then the other's by `closing`.
  template <class Opening, class Closing>
  void sweep(bool forward, Opening&& opening, Closing&& closing) {
    if (sparse) {
      for (const std::int64_t c : forward ? red : black) opening(c);
      for (const std::int64_t c : forward ? black : red) closing(c);
      return;
    }
    const int layers = dim == 3 ? size[2] : 1;
    const auto pass = [&](int colour, auto&& update) {
      for (int pz = 1; pz <= layers; ++pz)
        for (int py = 1; py <= size[1]; ++py) {
          const std::int64_t row = (dim == 3 ? pz * l : 0) + py * w;
          const int z = dim == 3 ? pz : 0;
          for (std::int64_t c = row + 1 + (((1 + py + z) ^ colour) & 1); c <= row + size[0]; c += 2) update(c);
        }
    };
    pass(forward ? 0 : 1, opening);
    pass(forward ? 1 : 0, closing);
  }

  /// r = b - a x, in one pass (b is 0 off the unknowns, so r is too).
  void residual() {
    const double* const v = x.data();
    if (unit) {
      forEach([&](std::int64_t c) { r[c] = b[c] - applied<true>(v, c); });
    } else {
      forEach([&](std::int64_t c) { r[c] = b[c] - applied<false>(v, c); });
    }
  }

  /// below.b = this level's r summed over each aggregate (piecewise-constant restriction). A dense level gathers by
  /// coordinates, reading no index arrays: r is 0 off the unknowns and in the padding, and an aggregate with no
  /// unknown is no coarse unknown.
  void restrictTo(Level& below) const {
    if (sparse) {
      below.zero(below.b);
      for (std::size_t k = 0; k < member.size(); ++k) below.b[parent[k]] += r[member[k]];
      return;
    }
    const int layers = dim == 3 ? below.size[2] : 1;
    for (int qz = 0; qz < layers; ++qz)
      for (int qy = 0; qy < below.size[1]; ++qy) {
        const std::int64_t out = below.padded(0, qy, qz);
        const std::int64_t in[4] = {padded(0, 2 * qy, 2 * qz), padded(0, 2 * qy + 1, 2 * qz),
                                    dim == 3 ? padded(0, 2 * qy, 2 * qz + 1) : 0,
                                    dim == 3 ? padded(0, 2 * qy + 1, 2 * qz + 1) : 0};
        for (int qx = 0; qx < below.size[0]; ++qx) {
          double sum = r[in[0] + 2 * qx] + r[in[0] + 2 * qx + 1] + r[in[1] + 2 * qx] + r[in[1] + 2 * qx + 1];
          if (dim == 3) sum += r[in[2] + 2 * qx] + r[in[2] + 2 * qx + 1] + r[in[3] + 2 * qx] + r[in[3] + 2 * qx + 1];
          below.b[out + qx] = sum;
        }
      }
  }

  /// x += weight times below.x at each unknown's aggregate (the interpolation), by coordinates on a dense level.
  void correctFrom(const Level& below, double weight) {
    if (sparse) {
      for (std::size_t k = 0; k < member.size(); ++k) x[member[k]] += weight * below.x[parent[k]];
      return;
    }
    const int layers = dim == 3 ? size[2] : 1;
    for (int pz = 0; pz < layers; ++pz)
      for (int py = 0; py < size[1]; ++py) {
        const std::int64_t row = padded(0, py, pz), coarse_row = below.padded(0, py / 2, pz / 2);
        for (int px = 0; px < size[0]; ++px)
          if (inverse_d[row + px] != 0.0) x[row + px] += weight * below.x[coarse_row + px / 2];
      }
  }

  /// The aggregated level below this one (sets `parent`).
  Level coarsen() {
    Level coarse;
    std::array<int, 3> s = size;
    for (int a = 0; a < dim; ++a) s[a] = (size[a] + 1) / 2;
    coarse.shape(dim, s);
    const std::int64_t n = static_cast<std::int64_t>(member.size());
    parent.resize(static_cast<std::size_t>(n));
    HugePageVector<std::uint8_t> used(static_cast<std::size_t>(coarse.total), 0);
    for (std::int64_t k = 0; k < n; ++k) {
      const std::int64_t c = member[k];
      const int pz = dim == 3 ? static_cast<int>(c / l) - 1 : 0;
      const int py = static_cast<int>((c % l) / w) - 1, px = static_cast<int>(c % w) - 1;
      parent[k] = coarse.padded(px / 2, py / 2, pz / 2);
      used[parent[k]] = 1;
    }
    for (std::int64_t c = 0; c < coarse.total; ++c)
      if (used[c]) coarse.member.push_back(c);
    // Galerkin with piecewise-constant interpolation: a face joins two cells of one aggregate (its coupling adds
    // twice to the aggregate's diagonal) or of two neighbouring ones (it adds to their coarse face).
    const HugePageVector<double>* const face[3] = {&cx, &cy, &cz};
    HugePageVector<double>* const coarse_face[3] = {&coarse.cx, &coarse.cy, &coarse.cz};
    for (std::int64_t k = 0; k < n; ++k) {
      const std::int64_t c = member[k], pc = parent[k];
      coarse.d[pc] += d[c];
      for (int a = 0; a < dim; ++a) {
        const double coupling = (*face[a])[c];
        if (coupling == 0.0) continue;
        const int along = a == 0 ? static_cast<int>(c % w) - 1
                          : a == 1 ? static_cast<int>((c % l) / w) - 1
                                   : static_cast<int>(c / l) - 1;
        if (along % 2 == 0) {
          coarse.d[pc] += 2.0 * coupling;
        } else {
          (*coarse_face[a])[pc] += coupling;
        }
      }
    }
    coarse.finish();
    return coarse;
  }

  void finish() {
    for (const std::int64_t c : member) inverse_d[c] = 1.0 / d[c];
    sparse = static_cast<std::int64_t>(member.size()) * 4 < last - first;
    if (sparse)
      for (const std::int64_t c : member) {
        const std::int64_t colour = (c % w + (c % l) / w + (dim == 3 ? c / l : 0)) & 1;  // padded coordinates
        (colour == 0 ? red : black).push_back(c);
      }
  }

  /// The matrix over the unknowns, in compressed rows (for the direct coarsest solve).
  RowMatrix rows() const {
    RowMatrix m;
    HugePageVector<int> number(static_cast<std::size_t>(total), -1);
    for (std::size_t k = 0; k < member.size(); ++k) number[member[k]] = static_cast<int>(k);
    for (const std::int64_t c : member) {
      const std::pair<std::int64_t, double> entries[7] = {
          {c - l, dim == 3 ? cz[c - l] : 0.0}, {c - w, cy[c - w]}, {c - 1, cx[c - 1]}, {c, d[c]},
          {c + 1, cx[c]},                      {c + w, cy[c]},     {c + l, dim == 3 ? cz[c] : 0.0}};
      for (const auto& [at, value] : entries)
        if (value != 0.0 && at >= 0 && at < total && number[at] >= 0) {
          m.column.push_back(number[at]);
          m.value.push_back(value);
        }
      m.start.push_back(static_cast<int>(m.column.size()));
    }
    return m;
  }
};

/// LDL' of the coarsest level, in AMD order.
struct DirectSolve {
  int n = 0;
  HugePageVector<int> lp, parent, lnz, flag, li, pattern, perm, inverse;
  HugePageVector<double> lx, d, y;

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

  void solve(const HugePageVector<double>& b, HugePageVector<double>& x) {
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
  /// The finest level is the box of the problem's cells (a later peel's may be small), padded.
  explicit Multigrid(const GridProblem& problem) : unknowns_(problem.a.rows()) {
    const int dim = problem.size[2] > 1 ? 3 : 2;
    const std::int64_t nx = problem.size[0], layer = nx * problem.size[1];
    const auto coordinates = [&](std::int64_t c) {
      return std::array<int, 3>{static_cast<int>(c % nx), static_cast<int>((c / nx) % problem.size[1]),
                                static_cast<int>(c / layer)};
    };
    std::array<int, 3> lo = problem.size, hi{0, 0, 0};
    for (const std::int64_t c : problem.cell) {
      const auto at = coordinates(c);
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], at[a]);
        hi[a] = std::max(hi[a], at[a] + 1);
      }
    }
    std::array<int, 3> box{1, 1, 1};
    for (int a = 0; a < 3; ++a) box[a] = std::max(1, hi[a] - lo[a]);
    levels_.emplace_back();
    Level& fine = levels_[0];
    fine.shape(dim, box);
    fine.member.resize(static_cast<std::size_t>(unknowns_));
    for (int i = 0; i < unknowns_; ++i) {
      const auto at = coordinates(problem.cell[i]);
      fine.member[i] = fine.padded(at[0] - lo[0], at[1] - lo[1], at[2] - lo[2]);
    }
    // The stencil from the matrix: a coupling with the next cell along an axis is that face's.
    for (int i = 0; i < unknowns_; ++i) {
      const std::int64_t c = fine.member[i];
      for (int q = problem.a.start[i]; q < problem.a.start[i + 1]; ++q) {
        const int j = problem.a.column[q];
        const std::int64_t delta = problem.cell[j] - problem.cell[i];
        const double v = problem.a.value[q];
        if (j == i) fine.d[c] = v;
        else if (delta == 1) fine.cx[c] = v;
        else if (delta == nx) fine.cy[c] = v;
        else if (delta == layer && dim == 3) fine.cz[c] = v;
      }
    }
    fine.unit = std::all_of(problem.a.value.begin(), problem.a.value.end(),
                            [](double v) { return v >= 0.0 || v == -1.0; });  // diagonals, and couplings of -1
    fine.finish();
    while (static_cast<int>(levels_.back().member.size()) > kCoarsest) {
      Level next = levels_.back().coarsen();
      if (next.member.size() * 5 > levels_.back().member.size() * 4) break;  // it no longer shrinks
      levels_.push_back(std::move(next));
    }
    levels_.back().parent.clear();
    direct_ = std::make_unique<DirectSolve>(levels_.back().rows());
    coarse_b_.resize(levels_.back().member.size());
    coarse_x_.resize(levels_.back().member.size());
  }

  /// Conjugate gradients on a x = b from x (both over the problem's unknowns), preconditioned by one V-cycle. Runs
  /// to the rounding floor: until the residual falls below 1e-16 |b| or stops falling (less than a factor 3 in
  /// three iterations). Returns the iterations.
  int solve(const HugePageVector<double>& b_in, HugePageVector<double>& x_in, int max_iterations) {
    Level& fine = levels_[0];
    const std::size_t total = static_cast<std::size_t>(fine.total);
    HugePageVector<double> x(total, 0.0), r(total, 0.0), p(total, 0.0), q(total, 0.0);
    HugePageVector<double>& b = fine.b;  // the V-cycle's input and output are the finest level's b and x
    HugePageVector<double>& z = fine.x;
    std::fill(b.begin(), b.end(), 0.0);
    for (int i = 0; i < unknowns_; ++i) {
      x[fine.member[i]] = x_in[i];
      b[fine.member[i]] = b_in[i];
    }
    const auto dot = [&](const HugePageVector<double>& u, const HugePageVector<double>& v) {
      double s = 0.0;
      fine.forEach([&](std::int64_t c) { s += u[c] * v[c]; });
      return s;
    };
    fine.multiply(x, q);
    fine.forEach([&](std::int64_t c) { r[c] = b[c] - q[c]; });
    const double b_norm = std::sqrt(dot(b, b));
    int it = 0;
    // The V-cycle reads its right-hand side from the finest level's b and leaves it as it was: r is lent to it.
    const auto precondition = [&] {
      std::swap(b, r);
      cycle(0);
      std::swap(b, r);
    };
    if (b_norm > 0.0) {
      precondition();
      p = z;
      double rz = dot(r, z);
      std::vector<double> history{std::sqrt(dot(r, r))};
      while (it < max_iterations) {
        fine.multiply(p, q);
        const double pq = dot(p, q);
        if (!(pq > 0.0)) break;
        const double alpha = rz / pq;
        double norm = 0.0;
        fine.forEach([&](std::int64_t c) {
          x[c] += alpha * p[c];
          r[c] -= alpha * q[c];
          norm += r[c] * r[c];
        });
        ++it;
        norm = std::sqrt(norm);
        history.push_back(norm);
        if (norm <= 1e-16 * b_norm) break;
        if (it >= 3 && norm > history[history.size() - 4] / 3.0) break;
        precondition();
        const double rz_next = dot(r, z);
        const double beta = rz_next / rz;
        rz = rz_next;
        fine.forEach([&](std::int64_t c) { p[c] = z[c] + beta * p[c]; });
      }
    } else {
      std::fill(x.begin(), x.end(), 0.0);
    }
    for (int i = 0; i < unknowns_; ++i) x_in[i] = x[fine.member[i]];
    return it;
  }

 private:
  /// The coarse correction is over-weighted, as in Braess's plain aggregation (piecewise-constant interpolation
  /// underestimates a smooth error's energy): at 512^2 with one sweep each way, 1.8 took 27 iterations where 1
  /// took 61. Below 2, so the V-cycle stays a positive definite preconditioner.
  static constexpr double kOverCorrection = 1.8;
  /// Red-black sweeps before and after the coarse correction: with two, 20 iterations at 512^2 (31 with one), and
  /// 16 to 18 in 3-D (28 to 31); about a fifth less time.
  static constexpr int kSweeps = 2;

  /// One V-cycle on level l's b, into its x: forward Gauss-Seidel sweeps from 0, the coarse correction, backward
  /// sweeps.
  void cycle(std::size_t at) {
    Level& here = levels_[at];
    if (at + 1 == levels_.size()) {  // x is 0 off the unknowns, and the direct solve sets every unknown
      for (std::size_t k = 0; k < here.member.size(); ++k) coarse_b_[k] = here.b[here.member[k]];
      direct_->solve(coarse_b_, coarse_x_);
      for (std::size_t k = 0; k < here.member.size(); ++k) here.x[here.member[k]] = coarse_x_[k];
      return;
    }
    for (int k = 0; k < kSweeps; ++k) here.smooth(true, k == 0);
    here.residual();
    Level& below = levels_[at + 1];
    here.restrictTo(below);
    cycle(at + 1);
    here.correctFrom(below, kOverCorrection);
    for (int k = 0; k < kSweeps; ++k) here.smooth(false);
  }

  int unknowns_;
  std::deque<Level> levels_;
  std::unique_ptr<DirectSolve> direct_;
  HugePageVector<double> coarse_b_, coarse_x_;
};

/// The problem of the next peel. Its unknowns are those of the part (`part_rows` of them, `global` giving their
/// numbers in `problem`) not kept, that the kept values reach through the rest: the others have no source and stay
/// 0. Its data are the kept values: b_i = -sum of a_ij u_j over kept j. On return `global` numbers the next part's.
void nextPeel(const GridProblem& problem, const HugePageVector<double>& u, const HugePageVector<std::uint8_t>& kept,
              int part_rows, HugePageVector<int>& global, GridProblem& next, HugePageVector<double>& next_data) {
  const int n = problem.a.rows();
  // The rest, with the kept values as data: b_i = -sum of a_ij u_j over kept j. Only cells joined to that data
  // through the rest are unknowns of the next peel; the others have no source and stay 0.
  HugePageVector<int> local_of(n, -1);
  HugePageVector<int> next_global, queue;
  HugePageVector<std::uint8_t> queued(n, 0);
  for (int i = 0; i < part_rows; ++i) {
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
  global = std::move(next_global);
}

}  // namespace

bool solveByPeeling(const GridProblem& problem, const HugePageVector<double>& b, HugePageVector<double>& u, int max_peels,
                    PeelingStats* stats) {
  const int n = problem.a.rows();
  u.assign(n, 0.0);
  PeelingStats local;
  PeelingStats& st = stats ? *stats : local;
  st = PeelingStats{};
  GridProblem later;       // the problem of a peel after the first
  const GridProblem* part = &problem;
  HugePageVector<double> later_data;  // its right-hand side
  const HugePageVector<double>* data = &b;
  HugePageVector<int> global(n);      // the part's unknowns' numbers in `problem`
  for (int i = 0; i < n; ++i) global[i] = i;
  HugePageVector<std::uint8_t> kept(n, 0);
  while (part->a.rows() > 0) {
    if (st.peels == max_peels) return false;
    HugePageVector<double> x(part->a.rows(), 0.0);
    // Solved for data scaled to a largest value of 1: conjugate gradients square their vectors' entries, which
    // underflow below 1e-154.
    const double scale = *std::max_element(data->begin(), data->end());
    if (!(scale > 0.0)) break;
    HugePageVector<double> scaled(data->size());
    for (std::size_t i = 0; i < scaled.size(); ++i) scaled[i] = (*data)[i] / scale;
    if (part->a.rows() <= kDirectPeel) {
      // A small peel (often a few corners far apart, whose box would be most of the grid): LDL' directly.
      DirectSolve(part->a).solve(scaled, x);
    } else {
      Multigrid(*part).solve(scaled, x, 200);
    }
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
    GridProblem next;
    HugePageVector<double> next_data;
    nextPeel(problem, u, kept, part->a.rows(), global, next, next_data);
    later = std::move(next);
    later_data = std::move(next_data);
    part = &later;
    data = &later_data;
  }
  return true;
}

}  // namespace swirl::detail
