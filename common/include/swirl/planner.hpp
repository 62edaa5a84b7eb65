#pragma once
// The EHPC purpose field of one agent (section IV.A, eq. 11-13): a harmonic potential on a grid, built only from
// the obstacle boundary this agent has sensed itself (Gamma'_i, eq. 4-5), and solved again whenever its ring
// finds boundary it did not know (Q_i = 1). In the known-map mode the obstacles are given up front instead.

#include "swirl/controller.hpp"
#include "swirl/harmonic.hpp"

#include <vector>

namespace swirl {

class HarmonicPlanner : public PurposeField {
 public:
  /// A grid of params.purpose.cell over the workspace. Obstacles are grown by the agent's radius (the field steers
  /// the centre). `known_obstacles` is used only when params.purpose.known_map is true.
  HarmonicPlanner(const AgentParams& params, const Vec3& workspace_min, const Vec3& workspace_max, int dimension,
                  const std::vector<Obstacle>& known_obstacles);

  /// Adds the boundary the ring sees to Gamma'_i (eq. 5) and re-solves if any of it is new. Returns Q_i.
  bool observe(const Vec3& x, const Sensing& sensing);

  /// ug = min(max_speed, kg |C - x|) along the descent direction of V (eq. 11) [m/s].
  Vec3 velocity(const Vec3& x) const override;

  /// Solves after the first one.
  int replans() const { return field_.solves() - 1; }
  const HarmonicField& field() const { return field_; }

 private:
  /// Marks every cell whose centre is within the agent's radius of p; returns whether one was new.
  bool growAround(const Vec3& p);

  AgentParams params_;
  HarmonicField field_;
};

}  // namespace swirl
