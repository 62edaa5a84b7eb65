#pragma once
// What one agent remembers of its neighbours from its own successive sensing samples: which of them hold still
// (a dead, frozen or stopped body), and on which side it passes each one. It knows its own position, so a
// neighbour's place is its own position plus the sensed offset. Nothing here is told by the world.
// Units: metres, seconds. Frame: world.

#include "swirl/controller.hpp"

#include <vector>

namespace swirl {

class StillnessMemory {
 public:
  /// A neighbour holds still once it has stayed within `tolerance` [m] of one place for `still_after` [s].
  explicit StillnessMemory(double still_after = 2.0, double tolerance = 1e-3)
      : still_after_(still_after), tolerance_(tolerance) {}

  /// Takes in one sample at `time` [s] from position `x`, and sets each neighbour's `sense` in `sensing`: the
  /// common sense (+1) for a moving one; for a still one, the side to pass it on, chosen once when it is first
  /// seen still: the tangent of eq. 16 or its reverse, whichever points more along ug and away from the sensed
  /// obstacle boundary and the other still bodies. `axis` is the circulation axis.
  void observe(const Vec3& x, double time, const Vec3& ug, const Vec3& axis, Sensing& sensing);

  /// Sets the senses as observe() would, from what is remembered, without taking the sample in (RK4's stages).
  void mark(const Vec3& x, Sensing& sensing) const;

 private:
  struct Remembered {
    Vec3 anchor;    ///< where it has held since `since` [m]
    double radius;  ///< [m]
    double since;   ///< [s]
    int sense;      ///< 0 until it is seen still; then the side to pass it on
  };
  const Remembered* find(const Vec3& place, double radius) const;

  double still_after_;
  double tolerance_;
  std::vector<Remembered> bodies_;
  std::vector<Remembered> next_;  ///< kept for its storage
};

}  // namespace swirl
