#pragma once
// The paper's conditions for convergence (eq. 3 and eq. 23), checked on a scenario. A failed condition does not
// stop a run; it means the guarantee of Proposition 1 does not hold there, and the user is told where.

#include "swirl/scenario.hpp"

#include <string>
#include <vector>

namespace swirl {

/// A place where the free space between two boundaries is narrower than condition 3 of eq. 23 needs.
struct NarrowPassage {
  Vec3 where = Vec3::Zero();  ///< the narrowest point found, between the two boundaries [m]
  double width = 0.0;         ///< the free width there [m]
  int first = 0;              ///< obstacle index, or -1 - k for workspace side k (x min, x max, y min, ...)
  int second = 0;
};

/// Condition 3 of eq. 23: every free point lies in a free ball of radius xi = rho'_1 + rho'_2, the expanded radii
/// (radius + sensing_range) of the two largest agents; so a passage must be 2 xi wide. Returns 2 xi [m].
double neededPassageWidth(const Scenario& scenario);

/// Passages narrower than `needed` [m] between pairs of obstacles or workspace sides that do not touch, found on a
/// grid of spacing about `needed` / 16 (coarser when that would take more than about 4e6 boundary queries). The
/// narrowest place of each such pair is reported, narrowest pair first.
std::vector<NarrowPassage> narrowPassages(const Scenario& scenario, double needed);

/// Names a boundary of narrowPassages: "obstacles[2]" or "the workspace side x = -10".
std::string boundaryName(const Scenario& scenario, int boundary);

/// The warnings of condition 3 for this scenario (none for a single agent, which has no conflict to resolve) ("the passage at (x, y) ... is 1.6 wide; 2.4 needed ...").
std::vector<std::string> passageWarnings(const Scenario& scenario);

}  // namespace swirl
