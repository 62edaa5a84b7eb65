#include "swirl/validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace swirl {
namespace {

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

/// The workspace sides as walls whose normals point inwards: x min, x max, y min, y max (, z min, z max).
std::vector<HalfSpace> workspaceSides(const Scenario& s) {
  std::vector<HalfSpace> sides;
  for (int k = 0; k < s.dimension; ++k) {
    Vec3 n = Vec3::Zero();
    n[k] = 1.0;
    sides.push_back({s.workspace_min, n});
    sides.push_back({s.workspace_max, -n});
  }
  return sides;
}

}  // namespace

double neededPassageWidth(const Scenario& s) {
  std::vector<double> expanded;
  for (const AgentParams& a : s.agents) expanded.push_back(a.radius + a.sensing_range);
  std::sort(expanded.rbegin(), expanded.rend());
  const double xi = expanded.empty() ? 0.0 : expanded[0] + (expanded.size() > 1 ? expanded[1] : expanded[0]);
  return 2.0 * xi;
}

std::string boundaryName(const Scenario& s, int boundary) {
  if (boundary >= 0) return "obstacles[" + std::to_string(boundary) + "]";
  const int side = -1 - boundary;
  const int axis = side / 2;
  const double at = side % 2 == 0 ? s.workspace_min[axis] : s.workspace_max[axis];
  return std::string("the workspace side ") + "xyz"[axis] + " = " + number(at);
}

std::vector<NarrowPassage> narrowPassages(const Scenario& s, double needed) {
  std::vector<Obstacle> boundaries = s.obstacles;
  const std::vector<HalfSpace> sides = workspaceSides(s);
  for (const HalfSpace& h : sides) boundaries.push_back(h);
  const int n_obstacles = static_cast<int>(s.obstacles.size());
  auto label = [&](std::size_t k) { return k < s.obstacles.size() ? static_cast<int>(k) : n_obstacles - 1 - static_cast<int>(k); };

  // Grid spacing: needed / 16, coarser when the workspace would need too many points: at most about 4e6 boundary
  // queries in all, so the check stays well under a second for any scenario. The volume estimate misses the one
  // point more per axis, which counts when the workspace is thinner than h along an axis: h grows then.
  const Vec3 extent = s.workspace_max - s.workspace_min;
  double volume = 1.0;
  for (int k = 0; k < s.dimension; ++k) volume *= extent[k];
  const double queries_per_point = static_cast<double>(boundaries.size());
  auto pointsAlong = [&](int k, double spacing) { return std::floor(extent[k] / spacing) + 1.0; };
  auto queries = [&](double spacing) {
    double n = queries_per_point;
    for (int k = 0; k < s.dimension; ++k) n *= pointsAlong(k, spacing);
    return n;
  };
  double h = std::max(needed / 16.0, std::pow(volume * queries_per_point / 4e6, 1.0 / s.dimension));
  while (queries(h) > 4e6 && queries(h) > queries_per_point) h *= 1.05;
  int count[3] = {1, 1, 1};
  for (int k = 0; k < s.dimension; ++k) count[k] = static_cast<int>(pointsAlong(k, h));

  // For each pair of boundaries: do they touch (some point within h of both), and the narrowest medial point
  // (equidistant to within h, the two nearest boundaries of that point).
  std::map<std::pair<int, int>, NarrowPassage> narrowest;
  std::map<std::pair<int, int>, bool> touching;
  std::vector<BoundaryQuery> q(boundaries.size());
  for (int i = 0; i < count[0]; ++i)
    for (int j = 0; j < count[1]; ++j)
      for (int l = 0; l < count[2]; ++l) {
        Vec3 p = s.workspace_min + h * Vec3(i, j, l);
        if (s.dimension == 2) p.z() = 0.0;
        for (std::size_t k = 0; k < boundaries.size(); ++k) q[k] = nearestBoundary(boundaries[k], p);
        for (std::size_t u = 0; u < q.size(); ++u)  // every pair within h of one point touches
          for (std::size_t v = u + 1; v < q.size() && q[u].signed_distance <= h; ++v)
            if (q[v].signed_distance <= h) touching[{std::min(label(u), label(v)), std::max(label(u), label(v))}] = true;
        // The nearest boundary a, and the nearest b whose nearest point is elsewhere (a wall that coincides with a
        // workspace side is the same side of the passage, not the other one).
        std::size_t a = 0;
        for (std::size_t k = 1; k < q.size(); ++k)
          if (q[k].signed_distance < q[a].signed_distance) a = k;
        if (q[a].signed_distance < 0.0) continue;  // inside an obstacle
        std::size_t b = q.size();
        for (std::size_t k = 0; k < q.size(); ++k)
          if (k != a && (q[k].point - q[a].point).norm() > 2.0 * h &&
              (b == q.size() || q[k].signed_distance < q[b].signed_distance))
            b = k;
        if (b == q.size() || q[b].signed_distance - q[a].signed_distance > h) continue;  // not on a medial axis
        const std::pair<int, int> key{std::min(label(a), label(b)), std::max(label(a), label(b))};
        const double width = q[a].signed_distance + q[b].signed_distance;
        auto it = narrowest.find(key);
        if (it == narrowest.end() || width < it->second.width) narrowest[key] = {p, width, key.first, key.second};
      }
  std::vector<NarrowPassage> out;
  for (const auto& [key, passage] : narrowest)
    if (!touching.count(key) && passage.width < needed) out.push_back(passage);
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.width < y.width; });
  // One report per place: a wall along a workspace side makes the same passage twice.
  std::vector<NarrowPassage> distinct;
  for (const NarrowPassage& p : out)
    if (std::none_of(distinct.begin(), distinct.end(),
                     [&](const NarrowPassage& r) { return (r.where - p.where).norm() < needed; }))
      distinct.push_back(p);
  return distinct;
}

std::vector<std::string> passageWarnings(const Scenario& s) {
  std::vector<std::string> warnings;
  if (s.agents.size() < 2) return warnings;  // one agent has no conflict to resolve
  const double needed = neededPassageWidth(s);
  for (const NarrowPassage& p : narrowPassages(s, needed)) {
    std::string where = "(" + number(p.where.x()) + ", " + number(p.where.y());
    if (s.dimension == 3) where += ", " + number(p.where.z());
    warnings.push_back(s.source + ": the passage at " + where + ") between " + boundaryName(s, p.first) + " and " +
                       boundaryName(s, p.second) + " is " + number(p.width) + " wide; " + number(needed) +
                       " needed (eq. 23, condition 3: twice the two largest expanded radii); the convergence "
                       "guarantee does not hold");
  }
  return warnings;
}

}  // namespace swirl
