#pragma once
// When an agent gives way: it has made no headway along its purpose field for a while, and a body it has seen hold
// still stands close ahead of it (a dead body, or a living agent wedged as it is). It then runs its purpose field backwards for
// a time drawn from its own id and the number of times it has given way, so that of two agents wedged against each
// other one comes back first and finds the way clear (binary exponential back-off, as on a shared Ethernet).
// Everything comes from the agent's own successive samples; nothing is told by the world.
// Units: metres, seconds. Frame: world.

#include "swirl/controller.hpp"

#include <limits>

namespace swirl {

class Yielding {
 public:
  /// For agent `params`. It gives way after `wait` [s] without `progress` [m] of headway: the path it has moved, each
  /// step projected on the direction of ug there, summed (so going around an obstacle as a harmonic field leads is
  /// headway, and going to and fro or around a loop is not).
  explicit Yielding(const AgentParams& params, double wait = 4.0, double progress = 0.05)
      : id_(params.id), radius_(params.radius), wait_(wait), progress_(progress) {}

  /// Takes in one sample at `time` [s] from position `x`, with ug and the still marks of stillness.hpp already set
  /// in `sensing`, and returns the weight of ug for this step: +1, or -1 while the agent gives way.
  double observe(const Vec3& x, double time, const Vec3& ug, const Sensing& sensing);

  /// The weight observe() last returned (RK4's stages).
  double weight() const { return giving_way_ ? -1.0 : 1.0; }

  /// How often it has given way so far.
  int times() const { return times_; }

  /// How long the `k`-th give-way (from 0) lasts for agent `id` [s]: 1 to 3 s, doubled for each of the first two.
  static double duration(int id, int k);

 private:
  int id_;
  double radius_;  ///< [m]
  double wait_;
  double progress_;
  Vec3 last_x_ = Vec3::Zero();
  Vec3 last_direction_ = Vec3::Zero();  ///< of ug at last_x_; zero while it gave way
  double headway_ = 0.0;                ///< summed since the start [m]
  double best_ = 0.0;                   ///< the most headway reached, at `since_` [m]
  double since_ = std::numeric_limits<double>::infinity();  ///< [s]; infinite until the first sample
  double until_ = -std::numeric_limits<double>::infinity();  ///< it gives way until then [s]
  bool giving_way_ = false;
  int times_ = 0;
};

}  // namespace swirl
