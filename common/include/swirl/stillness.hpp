#pragma once
// What one agent remembers of its neighbours from its own successive sensing samples: which of them hold still
// (a dead, frozen or stopped body), and on which side it passes each one. It knows its own position, so a
// neighbour's place is its own position plus the sensed offset. Nothing here is told by the world.
// Units: metres, seconds. Frame: world.

#include "swirl/controller.hpp"

#include <array>
#include <vector>

namespace swirl {

/// How long a neighbour must hold still to count as still [s].
inline constexpr double kStillAfter = 2.0;

class StillnessMemory {
 public:
  /// For an agent of radius `own_radius` [m]: its contact radius (shape.hpp), the half-width it passes a body
  /// with. A neighbour holds still once it has stayed within `tolerance` [m] of
  /// one place for `still_after` [s].
  explicit StillnessMemory(double own_radius, double still_after = kStillAfter, double tolerance = 1e-3)
      : own_radius_(own_radius), still_after_(still_after), tolerance_(tolerance) {}

  /// Takes in one sample at `time` [s] from position `x`, and sets each neighbour's `sense` in `sensing`: the
  /// common sense (+1) for a moving one; for a still one, the side to pass it on (chooseSide), and `still`.
  /// `axis` is the circulation axis.
  void observe(const Vec3& x, double time, const Vec3& ug, const Vec3& axis, Sensing& sensing);

  /// True when every neighbour of the last sample has been seen still: then, while they stay put, nothing this
  /// memory says will change.
  bool allStill() const {
    for (const Remembered& r : bodies_)
      if (r.sense == 0) return false;
    return true;
  }

  /// Sets the senses as observe() would, from what is remembered, without taking the sample in (RK4's stages).
  void mark(const Vec3& x, Sensing& sensing) const;

 private:
  struct Remembered {
    Vec3 anchor;    ///< where it has held since `since` [m]
    double radius;  ///< as sensed, which names it [m]
    double extent;  ///< the radius it is passed as: its contact radius for a shaped pair, else `radius` [m]
    double since;   ///< [s]
    int sense;      ///< 0 until it is seen still; then the side to pass it on
  };
  /// The remembered body at `place` (within the tolerance) of this radius, trying position `hint` first.
  const Remembered* find(const Vec3& place, double radius, std::size_t hint) const;
  bool isStill(const Remembered& r, double time) const { return time - r.since >= still_after_; }
  /// The two ways around still body `k` to where the agent leaves it for its goal (the point of the circle its
  /// centre follows around the body, in contact, in the direction of ug): [0] in the common sense of eq. 16, [1]
  /// against it. A way is open when no obstacle boundary and no other still body that this agent senses stands
  /// on it, so that the agent's disc fits between them and the body.
  struct Ways {
    std::array<bool, 2> open{true, true};
  };
  Ways waysAround(std::size_t k, const Vec3& x, double time, const Vec3& ug, const Vec3& axis,
                  const Sensing& sensing) const;
  /// The side to pass still body `k` on: +1 (the common sense) or -1. When one way is open and the other is not,
  /// the open one; otherwise the side chosen before, or, the first time, the common sense. So a choice changes
  /// only when its way is seen closed and the other open.
  int chooseSide(std::size_t k, const Vec3& x, double time, const Vec3& ug, const Vec3& axis,
                 const Sensing& sensing) const;

  double own_radius_;
  double still_after_;
  double tolerance_;
  std::vector<Remembered> bodies_;
  std::vector<Remembered> next_;  ///< kept for its storage
};

}  // namespace swirl
