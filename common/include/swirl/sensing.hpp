#pragma once
// The sensing ring S_i (eq. 2, 4, 6): which neighbours and which obstacle boundary each agent sees.
// This is the pure, in-process implementation. The world process answers the same questions with FCL.

#include "swirl/controller.hpp"
#include "swirl/geometry.hpp"

#include <utility>
#include <vector>

namespace swirl {

/// A body in the workspace, as the sensors see it.
struct Body {
  Vec3 position;
  double radius;         ///< rho [m]
  double sensing_range;  ///< ring width beyond the body [m]; 0 for a body that senses nothing
};

/// Pairs (i, j), i < j, whose centres are closer than `reach(i) + reach(j)`, with
/// reach = radius + sensing_range, sorted. A uniform grid makes it linear in the number of bodies.
std::vector<std::pair<int, int>> candidatePairs(const std::vector<Body>& bodies);

/// j is in i's ring when the disc D_j meets the ring: |x_j - x_i| < rho_i + range_i + rho_j (eq. 6).
inline bool inRing(const Body& i, const Body& j) {
  const double reach = i.radius + i.sensing_range + j.radius;
  return (j.position - i.position).squaredNorm() < reach * reach;
}

/// The ring sensing of every body: neighbours from `pairs` (each list in increasing index order) and, for every
/// obstacle whose boundary comes within the ring, its nearest boundary point (eq. 4).
void senseFromPairs(const std::vector<Body>& bodies, const std::vector<std::pair<int, int>>& pairs,
                    const std::vector<Obstacle>& obstacles, std::vector<Sensing>& out);

/// The boundary observation of one obstacle for one body, if it lies within the ring.
bool senseObstacle(const Body& body, const Obstacle& obstacle, BoundaryObservation& out);

}  // namespace swirl
