#include "swirl/sensing.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace swirl {
namespace {

struct CellKey {
  long long x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    return static_cast<std::size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
  }
};

}  // namespace

std::vector<std::pair<int, int>> candidatePairs(const std::vector<Body>& bodies) {
  std::vector<std::pair<int, int>> pairs;
  if (bodies.size() < 2) return pairs;
  double cell = 0.0;
  for (const Body& b : bodies) cell = std::max(cell, b.radius + b.sensing_range);
  cell *= 2.0;  // the largest reach(i) + reach(j)
  std::unordered_map<CellKey, std::vector<int>, CellHash> grid;
  grid.reserve(bodies.size() * 2);
  std::vector<CellKey> keys(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Vec3& p = bodies[i].position;
    keys[i] = {static_cast<long long>(std::floor(p.x() / cell)), static_cast<long long>(std::floor(p.y() / cell)),
               static_cast<long long>(std::floor(p.z() / cell))};
    grid[keys[i]].push_back(static_cast<int>(i));
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const CellKey& k = keys[i];
    const double reach_i = bodies[i].radius + bodies[i].sensing_range;
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({k.x + dx, k.y + dy, k.z + dz});
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if (j <= static_cast<int>(i)) continue;
            const double reach = reach_i + bodies[j].radius + bodies[j].sensing_range;
            if ((bodies[j].position - bodies[i].position).squaredNorm() < reach * reach)
              pairs.emplace_back(static_cast<int>(i), j);
          }
        }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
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
  std::vector<int> all(obstacle_count_);
  for (std::size_t o = 0; o < obstacle_count_; ++o) all[o] = static_cast<int>(o);
  out.obstacles.assign(bodies.size(), all);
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
  // Pairs are sorted by (i, j): appending in this order lists i's neighbours j > i in order, and j's neighbour i
  // in order of i. Sorting each list by neighbour index afterwards keeps the sum order independent of the finder.
  std::vector<std::vector<std::pair<int, NeighbourObservation>>> lists(bodies.size());
  for (const auto& [i, j] : candidates.pairs) {
    const Body& a = bodies[i];
    const Body& b = bodies[j];
    if (inRing(a, b)) lists[i].push_back({j, {b.position - a.position, b.radius}});
    if (inRing(b, a)) lists[j].push_back({i, {a.position - b.position, a.radius}});
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    auto& l = lists[i];
    std::sort(l.begin(), l.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    out[i].neighbours.reserve(l.size());
    for (const auto& e : l) out[i].neighbours.push_back(e.second);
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
