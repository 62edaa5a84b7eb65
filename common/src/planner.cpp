#include "swirl/planner.hpp"

#include <cmath>

namespace swirl {

HarmonicPlanner::HarmonicPlanner(const AgentParams& params, const Vec3& workspace_min, const Vec3& workspace_max,
                                 int dimension, const std::vector<Obstacle>& known_obstacles)
    : params_(params),
      field_(GridSpec::over(workspace_min, workspace_max, params.purpose.cell, dimension), params.goal,
             params.purpose.neumann ? ObstacleCondition::Neumann : ObstacleCondition::Dirichlet) {
  field_.setSolver(params.purpose.solver);
  if (params.purpose.known_map) field_.markObstacles(known_obstacles, params.radius);
  field_.solve();
}

bool HarmonicPlanner::growAround(const Vec3& p) {
  const GridSpec& g = field_.grid();
  const double r = params_.radius;
  const int reach = static_cast<int>(std::ceil(r / g.cell));
  int cx, cy, cz;
  field_.cellOf(p, cx, cy, cz);
  bool added = false;
  const int rz = g.nz > 1 ? reach : 0;
  for (int dz = -rz; dz <= rz; ++dz)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const int ix = cx + dx, iy = cy + dy, iz = cz + dz;
        if (ix < 0 || iy < 0 || iz < 0 || ix >= g.nx || iy >= g.ny || iz >= g.nz) continue;
        const Vec3 c = g.origin + g.cell * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
        Vec3 d = c - p;
        if (g.nz == 1) d.z() = 0.0;
        if (d.norm() < r) added |= field_.markObstacle(c);
      }
  return added;
}

bool HarmonicPlanner::observe(const Vec3& x, const Sensing& sensing) {
  if (params_.purpose.known_map) return false;
  bool discovered = false;
  for (const Vec3& offset : sensing.surface) discovered |= growAround(x + offset);
  if (discovered) field_.solve();
  return discovered;
}

Vec3 HarmonicPlanner::velocity(const Vec3& x) const {
  const Vec3 to_goal = params_.goal - x;
  const double distance = to_goal.norm();
  const double speed = std::min(params_.purpose.max_speed, params_.purpose.kg * distance);
  // Within a cell or so of the goal the grid cannot resolve it: head straight for C.
  if (distance < 1.5 * field_.grid().cell) return distance > 0.0 ? Vec3(speed * to_goal / distance) : Vec3(Vec3::Zero());
  return speed * field_.direction(x);
}

}  // namespace swirl
