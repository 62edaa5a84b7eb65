#include "swirl/sensing.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdint>

namespace swirl {
namespace {

/// The bucket of an integer cell in a table of 2^bits buckets. Cells are grouped in tiles of 4 x 4 (x 4 in 3-D):
/// a tile's cells take consecutive buckets, and the tile's place in the table is a hash of its coordinates
/// (Fibonacci hashing: large odd multipliers, then the product's high bits). So most neighbouring cells are
/// neighbours in memory, while a long line of bodies still spreads over the table.
inline std::size_t bucketOf(long long x, long long y, long long z, int bits, bool flat) {
  const int tile_bits = std::min(bits, flat ? 4 : 6);
  const auto u = [](long long v) { return static_cast<std::uint64_t>(v); };
  // The cell's place in its tile: the low two bits of each coordinate, interleaved.
  std::uint64_t local = flat ? (u(x) & 1) | (u(y) & 1) << 1 | (u(x) & 2) << 1 | (u(y) & 2) << 2
                             : (u(x) & 1) | (u(y) & 1) << 1 | (u(z) & 1) << 2 | (u(x) & 2) << 2 | (u(y) & 2) << 3 |
                                   (u(z) & 2) << 4;
  local &= (std::uint64_t{1} << tile_bits) - 1;
  if (tile_bits == bits) return static_cast<std::size_t>(local);
  const std::uint64_t tile = (u(x >> 2) * 0x9E3779B97F4A7C15ULL) ^ (u(y >> 2) * 0xC2B2AE3D27D4EB4FULL) ^
                             (u(z >> 2) * 0x165667B19E3779F9ULL);
  return static_cast<std::size_t>(((tile * 0xD6E8FEB86659FD93ULL) >> (64 - (bits - tile_bits))) << tile_bits | local);
}

}  // namespace

std::vector<std::pair<int, int>> candidatePairs(const std::vector<Body>& bodies) {
  std::vector<std::pair<int, int>> pairs;
  PairFinder().find(bodies, pairs);
  return pairs;
}

void PairFinder::find(const std::vector<Body>& bodies, std::vector<std::pair<int, int>>& pairs) {
  pairs.clear();
  const std::size_t n = bodies.size();
  if (n < 2) return;
  double cell = 0.0;
  for (const Body& b : bodies) cell = std::max(cell, b.radius + b.sensing_range);
  cell *= 2.0;  // the largest reach(i) + reach(j): a pair within reach lies in the same or neighbouring cells
  if (sweep(bodies, cell, pairs)) return;
  // Bodies spread over more cells than a 64-bit number counts: a spatial hash, filled by counting sort (linear).
  // The bodies of bucket b are sorted_[start_[b] .. start_[b + 1]), copied there compactly.
  const auto cellOf = [cell](double v) { return static_cast<long long>(std::floor(v / cell)); };
  int bits = 1;
  while ((std::size_t{1} << bits) < 2 * n) ++bits;
  const std::size_t buckets = std::size_t{1} << bits;
  bool flat = true;  // all in one layer of cells: a flat (2-D) scene needs only that layer
  const long long layer = cellOf(bodies[0].position.z());
  for (const Body& body : bodies) flat &= cellOf(body.position.z()) == layer;
  bucket_.resize(n);
  start_.assign(buckets + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = bodies[i].position;
    bucket_[i] = static_cast<std::uint32_t>(bucketOf(cellOf(p.x()), cellOf(p.y()), cellOf(p.z()), bits, flat));
    ++start_[bucket_[i] + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) start_[b + 1] += start_[b];
  fill_.assign(start_.begin(), start_.end() - 1);
  sorted_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Body& body = bodies[i];
    sorted_[fill_[bucket_[i]]++] = {body.position.x(), body.position.y(), body.position.z(),
                                    body.radius + body.sensing_range, static_cast<std::uint32_t>(i)};
  }
  // Each unordered pair of cells is visited once: a bucket with itself, and every cell with the half of its
  // neighbours that come "after" it (4 in 2-D, 13 in 3-D). That reads 5 (or 14) buckets per body instead of 9
  // (or 27). Cells that share a bucket give a pair twice at most, and sortPairs drops the copy.
  static constexpr int kForward[13][3] = {{1, 0, 0},   {-1, 1, 0},  {0, 1, 0},  {1, 1, 0},  {-1, -1, 1},
                                          {0, -1, 1},  {1, -1, 1},  {-1, 0, 1}, {0, 0, 1},  {1, 0, 1},
                                          {-1, 1, 1},  {0, 1, 1},   {1, 1, 1}};
  const int forward = flat ? 4 : 13;
  const auto test = [&pairs](const Entry& a, const Entry& b) {
    const double reach = a.reach + b.reach;
    const double dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
    if (dx * dx + dy * dy + dz * dz < reach * reach)
      pairs.emplace_back(static_cast<int>(std::min(a.index, b.index)), static_cast<int>(std::max(a.index, b.index)));
  };
  for (std::size_t b = 0; b < buckets; ++b)
    for (std::size_t k = start_[b]; k < start_[b + 1]; ++k) {
      const Entry& e = sorted_[k];
      const long long kx = cellOf(e.x), ky = cellOf(e.y), kz = cellOf(e.z);
      for (std::size_t m = k + 1; m < start_[b + 1]; ++m) test(e, sorted_[m]);
      for (int f = 0; f < forward; ++f) {
        const std::size_t other = bucketOf(kx + kForward[f][0], ky + kForward[f][1], kz + kForward[f][2], bits, flat);
        if (other == b) continue;  // already searched whole
        for (std::size_t m = start_[other]; m < start_[other + 1]; ++m) test(e, sorted_[m]);
      }
    }
  sortPairs(pairs, n, sort_buffer_, sort_start_);
}

/// Sort and sweep: the bodies sorted by the row-major number of their cell (a radix sort, linear), then each run of
/// one cell against the runs of its forward neighbours (1 and a row of 3 in 2-D; 1 and 4 rows of 3 in 3-D), found
/// by pointers that only move forward. Every memory access is sequential, where a hash's neighbour lookups jump
/// about the table, and that is what kept the time per body growing with N (docs/performance.md).
bool PairFinder::sweep(const std::vector<Body>& bodies, double cell, std::vector<std::pair<int, int>>& pairs) {
  const std::size_t n = bodies.size();
  const auto cellOf = [cell](double v) { return static_cast<long long>(std::floor(v / cell)); };
  // The box of occupied cells, slice by slice on the executor, then over the slices.
  std::array<std::array<long long, 6>, kSlices> box;
  const std::size_t slices = inSlices(parallel_, n, [&](std::size_t begin, std::size_t end, std::size_t s) {
    std::array<long long, 6>& b = box[s];  // lo x, y, z, then hi x, y, z
    for (int a = 0; a < 3; ++a) b[a] = b[a + 3] = cellOf(bodies[begin].position[a]);
    for (std::size_t i = begin; i < end; ++i)
      for (int a = 0; a < 3; ++a) {
        const long long k = cellOf(bodies[i].position[a]);
        b[a] = std::min(b[a], k), b[a + 3] = std::max(b[a + 3], k);
      }
  });
  long long lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = box[0][a], hi[a] = box[0][a + 3];
  for (std::size_t s = 1; s < slices; ++s)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], box[s][a]), hi[a] = std::max(hi[a], box[s][a + 3]);
  // One empty cell of margin on each side in x and y, so that x - 1, x + 1 and y - 1 never wrap into another row.
  const double wx = static_cast<double>(hi[0] - lo[0]) + 3, wy = static_cast<double>(hi[1] - lo[1]) + 3,
               wz = static_cast<double>(hi[2] - lo[2]) + 1;
  if (wx * wy * wz > 0x1p62) return false;
  const std::uint64_t W = static_cast<std::uint64_t>(wx), WH = W * static_cast<std::uint64_t>(wy);
  keyed_.resize(n), keyed_scratch_.resize(n);
  parallelIfMany(parallel_, n, kManyLightItems, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3& p = bodies[i].position;
      keyed_[i] = {static_cast<std::uint64_t>(cellOf(p.z()) - lo[2]) * WH +
                       static_cast<std::uint64_t>(cellOf(p.y()) - lo[1] + 1) * W +
                       static_cast<std::uint64_t>(cellOf(p.x()) - lo[0] + 1),
                   static_cast<std::uint32_t>(i)};
    }
  });
  // LSD radix sort, 11 bits a pass (a 2,048-entry count fits the L1 cache), as many passes as the largest key needs.
  const std::uint64_t top = WH * static_cast<std::uint64_t>(wz);
  std::size_t count[2049];
  for (int shift = 0; shift < 64 && (top >> shift) > 0; shift += 11) {
    std::fill(std::begin(count), std::end(count), 0);
    for (const Keyed& k : keyed_) ++count[((k.key >> shift) & 2047) + 1];
    for (int d = 0; d < 2048; ++d) count[d + 1] += count[d];
    for (const Keyed& k : keyed_) keyed_scratch_[count[(k.key >> shift) & 2047]++] = k;
    keyed_.swap(keyed_scratch_);
  }
  sorted_.resize(n), keys_.resize(n);
  parallelIfMany(parallel_, n, kManyLightItems, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      // Bodies given in no spatial order are a random gather: ask for them ahead of time.
      if (k + 16 < end) __builtin_prefetch(&bodies[keyed_[k + 16].index]);
      const Body& body = bodies[keyed_[k].index];
      sorted_[k] = {body.position.x(), body.position.y(), body.position.z(), body.radius + body.sensing_range,
                    keyed_[k].index};
      keys_[k] = keyed_[k].key;
    }
  });
  const bool flat = hi[2] == lo[2];
  // The forward neighbours of cell K: K + 1, and rows of three cells starting at K + offset - 1.
  const std::uint64_t rows[4] = {W, WH - W, WH, WH + W};
  const int row_count = flat ? 1 : 4;
  // The runs of cells that start in [from, to), each with its forward neighbours, into `out`.
  const auto sweepRuns = [&](std::size_t from, std::size_t to, std::vector<std::pair<int, int>>& out) {
    const auto test = [&](std::size_t a, std::size_t b) {
      const Entry &p = sorted_[a], &q = sorted_[b];
      const double reach = p.reach + q.reach;
      const double dx = q.x - p.x, dy = q.y - p.y, dz = q.z - p.z;
      if (dx * dx + dy * dy + dz * dz < reach * reach)
        out.emplace_back(static_cast<int>(std::min(p.index, q.index)), static_cast<int>(std::max(p.index, q.index)));
    };
    while (from > 0 && from < to && keys_[from] == keys_[from - 1]) ++from;  // the run there belongs to the range before
    std::size_t row_at[4] = {0, 0, 0, 0};
    for (int r = 0; r < row_count && from < to; ++r)
      row_at[r] = static_cast<std::size_t>(
          std::lower_bound(keys_.begin(), keys_.end(), keys_[from] + rows[r] - 1) - keys_.begin());
    for (std::size_t a = from; a < to;) {
      const std::uint64_t K = keys_[a];
      std::size_t b = a;
      while (b < n && keys_[b] == K) ++b;  // the run [a, b) of cell K
      for (std::size_t i = a; i < b; ++i)
        for (std::size_t j = i + 1; j < b; ++j) test(i, j);
      for (std::size_t j = b; j < n && keys_[j] == K + 1; ++j)
        for (std::size_t i = a; i < b; ++i) test(i, j);
      for (int r = 0; r < row_count; ++r) {
        const std::uint64_t first = K + rows[r] - 1, last = K + rows[r] + 1;
        std::size_t& at = row_at[r];
        while (at < n && keys_[at] < first) ++at;
        for (std::size_t j = at; j < n && keys_[j] <= last; ++j)
          for (std::size_t i = a; i < b; ++i) test(i, j);
      }
      a = b;
    }
  };
  // Each slice's pairs apart, then joined and sorted: any split gives the same list.
  range_pairs_.resize(kSlices);
  inSlices(parallel_, n, [&](std::size_t begin, std::size_t end, std::size_t s) {
    std::vector<std::pair<int, int>>& out = s == 0 ? pairs : range_pairs_[s];
    out.clear();
    sweepRuns(begin, end, out);
  });
  for (std::size_t s = 1; s < slices; ++s) pairs.insert(pairs.end(), range_pairs_[s].begin(), range_pairs_[s].end());
  sortPairs(pairs, n, sort_buffer_, sort_start_);
  return true;
}

void sortPairs(std::vector<std::pair<int, int>>& pairs, std::size_t n) {
  std::vector<std::pair<int, int>> buffer;
  std::vector<std::size_t> start;
  sortPairs(pairs, n, buffer, start);
}

void sortPairs(std::vector<std::pair<int, int>>& pairs, std::size_t n, std::vector<std::pair<int, int>>& buffer,
               std::vector<std::size_t>& start) {
  if (pairs.size() < 64) {
    std::sort(pairs.begin(), pairs.end());
  } else {
    buffer.resize(pairs.size());
    start.resize(n + 1);
    // By the second index, then stably by the first: sorted by (first, second).
    const auto pass = [&](std::vector<std::pair<int, int>>& from, std::vector<std::pair<int, int>>& to, bool first) {
      std::fill(start.begin(), start.end(), 0);
      for (const auto& p : from) ++start[static_cast<std::size_t>(first ? p.first : p.second) + 1];
      for (std::size_t k = 1; k <= n; ++k) start[k] += start[k - 1];
      for (const auto& p : from) to[start[static_cast<std::size_t>(first ? p.first : p.second)]++] = p;
    };
    pass(pairs, buffer, false);
    pass(buffer, pairs, true);
  }
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
}

bool senseObstacle(const Body& body, const Obstacle& obstacle, BoundaryObservation& out) {
  if (body.shape) {  // the obstacle's point nearest to the outline (shape.hpp)
    const NearestPoints np = nearestPoints(outlineOf(body), obstacle);
    if (np.gap >= body.sensing_range) return false;
    out.offset = np.on_b - body.position;
    out.normal = -np.normal;
    out.shaped = true;
    out.gap = np.gap;
    return true;
  }
  const BoundaryQuery q = nearestBoundary(obstacle, body.position);
  if (q.signed_distance - body.radius >= body.sensing_range) return false;
  out.offset = q.point - body.position;
  out.normal = q.normal;
  return true;
}

void GridProximity::query(const std::vector<Body>& bodies, ProximityAnswer& out) {
  pairs_.find(bodies, out.pairs);
  out.obstacles.resize(bodies.size());
  for (auto& list : out.obstacles) {
    list.resize(obstacle_count_);
    for (std::size_t o = 0; o < obstacle_count_; ++o) list[o] = static_cast<int>(o);
  }
}

void senseSurface(const Body& body, const Obstacle& obstacle, int dimension, std::vector<Vec3>& out) {
  // A lattice over the ring's bounding box; each lattice point within half a spacing of the boundary contributes
  // the boundary point nearest to it, if that lies in the ring.
  const double h = body.surface_spacing;
  const double reach = body.radius + body.sensing_range;
  const int n = static_cast<int>(std::ceil(reach / h));
  const double shell = 0.5 * h * std::sqrt(static_cast<double>(dimension));
  const int nz = dimension == 3 ? n : 0;
  for (int k = -nz; k <= nz; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const Vec3 c = body.position + h * Vec3(i, j, k);
        const BoundaryQuery q = nearestBoundary(obstacle, c);
        if (std::abs(q.signed_distance) > shell) continue;
        const Vec3 offset = q.point - body.position;
        if (offset.squaredNorm() < reach * reach) out.push_back(offset);
      }
}

void senseFromCandidates(const std::vector<Body>& bodies, const ProximityAnswer& candidates,
                         const std::vector<Obstacle>& obstacles, std::vector<Sensing>& out, int dimension,
                         const ParallelFor& parallel, const std::vector<int>* out_index) {
  const std::size_t n = bodies.size();
  if (!out_index) out.resize(n);
  // Each body's candidates, in increasing index: the pairs are sorted by (i, j), so one pass in their order gives
  // body b its i < b in increasing order before its j > b. So every list is in increasing neighbour index,
  // whatever engine found the pairs, and the controller's sums come out the same.
  std::vector<std::uint32_t> start(n + 1, 0), candidate(2 * candidates.pairs.size());
  for (const auto& [i, j] : candidates.pairs) ++start[i + 1], ++start[j + 1];
  for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (const auto& [i, j] : candidates.pairs) {
    candidate[fill[j]++] = static_cast<std::uint32_t>(i);
    candidate[fill[i]++] = static_cast<std::uint32_t>(j);
  }
  parallelIfMany(parallel, n, kManyItems, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      Sensing& s = out[out_index ? static_cast<std::size_t>((*out_index)[k]) : k];
      s.neighbours.clear();
      s.boundary.clear();
      s.surface.clear();
      s.contacts.clear();
      const Body& self = bodies[k];
      Outline own;  // made once, at the first pair where a body is not a disc
      bool own_made = false;
      for (std::uint32_t c = start[k]; c < start[k + 1]; ++c) {
        const Body& other = bodies[candidate[c]];
        if (!inRing(self, other)) continue;
        s.neighbours.push_back({other.position - self.position, other.radius, 1, false, other.stopping_distance});
        if (self.shape || other.shape) {  // the true outlines' nearest points (shape.hpp)
          if (!own_made) {
            own = outlineOf(self);
            own_made = true;
          }
          const NearestPoints np = nearestPoints(own, outlineOf(other));
          s.neighbours.back().contact = static_cast<int>(s.contacts.size());
          s.contacts.push_back({np.gap, np.normal, np.on_b - self.position,
                                other.shape ? contactRadius(*other.shape, other.radius) : other.radius});
        }
      }
      if (self.sensing_range <= 0.0) continue;
      for (int o : candidates.obstacles[k]) {
        BoundaryObservation obs;
        if (!senseObstacle(self, obstacles[o], obs)) continue;
        s.boundary.push_back(obs);
        if (self.surface_spacing > 0.0) senseSurface(self, obstacles[o], dimension, s.surface);
      }
    }
  });
}

}  // namespace swirl
