#pragma once
// The elimination order of the harmonic field's direct solver: nested dissection by grid slices. Internal to
// swirl_core (harmonic.cpp).

#include "huge_pages.hpp"

#include <suitesparse/amd.h>

#include <array>
#include <cstdlib>
#include <cstdint>
#include <utility>
#include <vector>

namespace swirl::detail {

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

}  // namespace swirl::detail
