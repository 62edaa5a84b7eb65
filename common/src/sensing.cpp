#include "swirl/sensing.hpp"

#include <algorithm>
#include <cmath>

namespace swirl {
namespace {

/// The bucket of an integer cell in a table of `mask + 1` buckets (a power of two).
inline std::size_t bucketOf(long long x, long long y, long long z, std::size_t mask) {
  return static_cast<std::size_t>((x * 73856093LL) ^ (y * 19349663LL) ^ (z * 83492791LL)) & mask;
}

}  // namespace

std::vector<std::pair<int, int>> candidatePairs(const std::vector<Body>& bodies) {
  std::vector<std::pair<int, int>> pairs;
  const std::size_t n = bodies.size();
  if (n < 2) return pairs;
  double cell = 0.0;
  for (const Body& b : bodies) cell = std::max(cell, b.radius + b.sensing_range);
  cell *= 2.0;  // the largest reach(i) + reach(j): a pair within reach lies in neighbouring cells
  // A spatial hash filled by counting sort (linear, no allocation per body): the bodies of bucket b are
  // order[start[b] .. start[b + 1]). Two cells may share a bucket; the distance test below sorts them out, and
  // sortPairs drops a pair found twice.
  std::size_t buckets = 1;
  while (buckets < 2 * n) buckets <<= 1;
  const std::size_t mask = buckets - 1;
  std::vector<long long> kx(n), ky(n), kz(n);
  std::vector<std::size_t> bucket(n), start(buckets + 1, 0), order(n);
  long long zmin = 0, zmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = bodies[i].position;
    kx[i] = static_cast<long long>(std::floor(p.x() / cell));
    ky[i] = static_cast<long long>(std::floor(p.y() / cell));
    kz[i] = static_cast<long long>(std::floor(p.z() / cell));
    zmin = i == 0 ? kz[i] : std::min(zmin, kz[i]);
    zmax = i == 0 ? kz[i] : std::max(zmax, kz[i]);
    bucket[i] = bucketOf(kx[i], ky[i], kz[i], mask);
    ++start[bucket[i] + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[bucket[i]]++] = i;
  }
  const long long dz_range = zmin == zmax ? 0 : 1;  // a flat (2-D) scene needs only its own layer
  for (std::size_t i = 0; i < n; ++i) {
    const double reach_i = bodies[i].radius + bodies[i].sensing_range;
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -dz_range; dz <= dz_range; ++dz) {
          const std::size_t b = bucketOf(kx[i] + dx, ky[i] + dy, kz[i] + dz, mask);
          for (std::size_t k = start[b]; k < start[b + 1]; ++k) {
            const std::size_t j = order[k];
            if (j <= i) continue;
            const double reach = reach_i + bodies[j].radius + bodies[j].sensing_range;
            if ((bodies[j].position - bodies[i].position).squaredNorm() < reach * reach)
              pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
          }
        }
  }
  sortPairs(pairs, n);
  return pairs;
}

void sortPairs(std::vector<std::pair<int, int>>& pairs, std::size_t n) {
  if (pairs.size() < 64) {
    std::sort(pairs.begin(), pairs.end());
  } else {
    std::vector<std::pair<int, int>> buffer(pairs.size());
    std::vector<std::size_t> start(n + 1);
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
  out.pairs = candidatePairs(bodies);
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
