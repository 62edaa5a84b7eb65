#pragma once
// The sensing ring S_i (eq. 2, 4, 6): which neighbours and which obstacle boundary each agent sees.
// This is the pure, in-process implementation. The world process answers the same questions with FCL.

#include "swirl/controller.hpp"
#include "swirl/geometry.hpp"
#include "swirl/parallel.hpp"

#include <utility>
#include <cstdint>
#include <vector>

namespace swirl {

/// A body in the workspace, as the sensors see it.
struct Body {
  Vec3 position;
  double radius;         ///< rho [m]
  double sensing_range;  ///< ring width beyond the body [m]; 0 for a body that senses nothing
  double surface_spacing = 0.0;  ///< > 0: also sample the obstacle boundary in the ring at about this spacing [m]
  double stopping_distance = 0.0;  ///< how far it would still travel braking now, its turn included [m] (dynamics.hpp); 0 for a single integrator
  /// Its shape when it is not a disc (then `radius` is its bounding radius), else null, turned by `heading` [rad]
  /// (shapeHeading(): fixed, or a unicycle's pose's).
  const ShapeParams* shape = nullptr;
  double heading = 0.0;
};

/// The outline of a body (shape.hpp): its disc, or its shape turned by its heading (2-D).
inline Outline outlineOf(const Body& body) {
  return body.shape ? outlineOf(*body.shape, body.radius, body.position, body.heading)
                    : outlineOf(ShapeParams{}, body.radius, body.position, 0.0);
}

/// Agent `p`'s body centred at `x`, a unicycle facing `theta`, for the gaps between true shapes; it senses nothing.
inline Body bodyOf(const AgentParams& p, const Vec3& x, double theta) {
  return {x, p.radius, 0.0, 0.0, 0.0, p.shape.kind == ShapeKind::Disc ? nullptr : &p.shape, shapeHeading(p, theta)};
}
/// bodyOf() at the start's heading.
inline Body bodyOf(const AgentParams& p, const Vec3& x) { return bodyOf(p, x, p.dynamics.heading); }

/// The gap between two bodies' outlines [m], negative in overlap: their centres' distance less the radii for two
/// discs, else between the true shapes.
inline double bodyGap(const Body& a, const Body& b) {
  if (!a.shape && !b.shape) return (a.position - b.position).norm() - a.radius - b.radius;
  return nearestPoints(outlineOf(a), outlineOf(b)).gap;
}

/// The gap between a body's outline and an obstacle [m], negative in penetration.
inline double obstacleGap(const Body& body, const Obstacle& obstacle) {
  if (!body.shape) return nearestBoundary(obstacle, body.position).signed_distance - body.radius;
  return nearestPoints(outlineOf(body), obstacle).gap;
}

/// Samples of the boundary of `obstacle` inside the ring of `body` (within radius + sensing_range of its centre),
/// about `body.surface_spacing` apart, appended to `out` as offsets from the body's centre. `dimension` is 2 or 3.
void senseSurface(const Body& body, const Obstacle& obstacle, int dimension, std::vector<Vec3>& out);

/// Pairs (i, j), i < j, whose centres are closer than `reach(i) + reach(j)`, with
/// reach = radius + sensing_range, sorted. A uniform grid of cells, sorted and swept, makes it linear in the
/// number of bodies.
std::vector<std::pair<int, int>> candidatePairs(const std::vector<Body>& bodies);

/// candidatePairs() with its buffers kept from one call to the next: once warm, a step allocates nothing. (Fresh
/// buffers on every call cost more in page faults and zeroing than the search itself at 5,000 bodies.)
class PairFinder {
 public:
  /// The pairs of candidatePairs(bodies), written to `pairs`.
  void find(const std::vector<Body>& bodies, std::vector<std::pair<int, int>>& pairs);

  /// Spreads the search over slices of the sorted bodies with `parallel`; the pairs are the same.
  void setParallel(ParallelFor parallel) { parallel_ = std::move(parallel); }

 private:
  ParallelFor parallel_ = serialFor;
  std::vector<std::vector<std::pair<int, int>>> range_pairs_;  ///< slices 1 on, kept for their storage
  struct Entry {  // a body in bucket order: where it is [m], how far it reaches [m] and its index (40 bytes)
    double x, y, z, reach;
    std::uint32_t index;
  };
  struct Keyed {  // a body's cell as one number (row-major over the occupied box of cells) and its index
    std::uint64_t key;
    std::uint32_t index;
  };
  /// The sort-and-sweep search; false (and nothing written) when the box of cells is too large for a 64-bit key.
  bool sweep(const std::vector<Body>& bodies, double cell, std::vector<std::pair<int, int>>& pairs);
  std::vector<std::uint32_t> bucket_, start_, fill_;
  std::vector<std::size_t> sort_start_;
  std::vector<Keyed> keyed_, keyed_scratch_;
  std::vector<std::uint64_t> keys_;
  std::vector<Entry> sorted_;
  std::vector<std::pair<int, int>> sort_buffer_;
};

/// Sorts pairs (i, j) of indices below `n` by (i, j) and drops duplicates, in O(pairs + n): two stable counting
/// passes, since a comparison sort of the pairs was the largest single cost of a 10,000-agent step. `buffer` and
/// `start` are scratch space.
void sortPairs(std::vector<std::pair<int, int>>& pairs, std::size_t n);
void sortPairs(std::vector<std::pair<int, int>>& pairs, std::size_t n, std::vector<std::pair<int, int>>& buffer,
               std::vector<std::size_t>& start);

/// j is in i's ring when the disc D_j meets the ring: |x_j - x_i| < rho_i + range_i + rho_j (eq. 6).
inline bool inRing(const Body& i, const Body& j) {
  const double reach = i.radius + i.sensing_range + j.radius;
  return (j.position - i.position).squaredNorm() < reach * reach;
}

/// The broadphase answers for one set of bodies.
struct ProximityAnswer {
  /// Pairs (i, j), i < j, sorted: a superset of those within reach (the contract of candidatePairs()).
  std::vector<std::pair<int, int>> pairs;
  /// For every body, the indices of the obstacles that may come within its reach, sorted.
  std::vector<std::vector<int>> obstacles;
};

/// Answers the broadphase questions of a step: which bodies may see each other, and which obstacles may come
/// within a body's reach (radius + sensing_range). Both come from one update of the engine. The exact tests that
/// follow are shared (inRing, senseObstacle), so every engine gives the same sensing. The world process uses FCL
/// (world/proximity/swirl/proximity.hpp); GridProximity is pure.
class ProximityEngine {
 public:
  virtual ~ProximityEngine() = default;
  virtual void query(const std::vector<Body>& bodies, ProximityAnswer& out) = 0;
  /// An executor the engine may spread its work with; the answers stay the same. Ignored by default.
  virtual void setParallel(const ParallelFor& /*parallel*/) {}
};

/// The pure engine: a uniform grid for the pairs; every obstacle is a candidate for every body.
class GridProximity : public ProximityEngine {
 public:
  explicit GridProximity(std::size_t obstacle_count) : obstacle_count_(obstacle_count) {}
  void query(const std::vector<Body>& bodies, ProximityAnswer& out) override;
  void setParallel(const ParallelFor& parallel) override { pairs_.setParallel(parallel); }

 private:
  std::size_t obstacle_count_;
  PairFinder pairs_;
};

/// The ring sensing of every body: neighbours from the candidate pairs (each list in increasing index order) and,
/// for every candidate obstacle whose boundary comes within the ring, its nearest boundary point (eq. 4).
/// Body k's sensing goes to out[k], or to out[(*out_index)[k]] when `out_index` is given (then `out` must be large
/// enough, and entries no body maps to are left as they are). `parallel` spreads the bodies; any split gives the
/// same lists.
void senseFromCandidates(const std::vector<Body>& bodies, const ProximityAnswer& candidates,
                         const std::vector<Obstacle>& obstacles, std::vector<Sensing>& out, int dimension = 2,
                         const ParallelFor& parallel = serialFor, const std::vector<int>* out_index = nullptr);

/// The boundary observation of one obstacle for one body, if it lies within the ring.
bool senseObstacle(const Body& body, const Obstacle& obstacle, BoundaryObservation& out);

}  // namespace swirl
