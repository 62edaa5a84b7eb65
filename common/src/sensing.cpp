#include "swirl/sensing.hpp"

#include <algorithm>
#include <cmath>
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
  // A spatial hash filled by counting sort (linear): the bodies of bucket b are sorted_[start_[b] .. start_[b + 1]),
  // copied there compactly so that the search reads them in sequence. The step's memory outgrows the caches as N
  // grows, so the table is kept small: 32-bit offsets, and cells recomputed from positions rather than stored.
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
                         const std::vector<Obstacle>& obstacles, std::vector<Sensing>& out, int dimension) {
  out.resize(bodies.size());
  for (Sensing& s : out) {
    s.neighbours.clear();
    s.boundary.clear();
    s.surface.clear();
  }
  // Pairs are sorted by (i, j). The first pass gives each j its neighbours i < j in increasing order; the second
  // appends each i's neighbours j > i in increasing order. So every list is in increasing neighbour index,
  // whatever engine found the pairs, and the controller's sums come out the same.
  for (const auto& [i, j] : candidates.pairs)
    if (inRing(bodies[j], bodies[i])) out[j].neighbours.push_back({bodies[i].position - bodies[j].position, bodies[i].radius});
  for (const auto& [i, j] : candidates.pairs)
    if (inRing(bodies[i], bodies[j])) out[i].neighbours.push_back({bodies[j].position - bodies[i].position, bodies[j].radius});
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].sensing_range <= 0.0) continue;
    for (int o : candidates.obstacles[i]) {
      BoundaryObservation obs;
      if (!senseObstacle(bodies[i], obstacles[o], obs)) continue;
      out[i].boundary.push_back(obs);
      if (bodies[i].surface_spacing > 0.0) senseSurface(bodies[i], obstacles[o], dimension, out[i].surface);
    }
  }
}

}  // namespace swirl
