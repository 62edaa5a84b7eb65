#pragma once
// When an agent gives way: it has made no headway along its purpose field for a while, its safety filter is what
// holds it (the filter took most of its command: a wedge, not an equilibrium of the fields of eq. 18, which stays as
// the paper has it), and a body it has seen hold still stands close ahead of it (a dead body, or a living agent
// wedged as it is). It then runs its purpose field
// backwards for a time drawn from its own id and the number of times it has given way since it last gained new
// ground, so that of two agents wedged against each other one comes back first and finds the way clear (binary
// exponential back-off, as on a shared Ethernet). After kAttempts it stops trying until it gains new ground, so a
// genuine trap stays one and its deadlock verdict can be confirmed. Everything comes from the agent's own
// successive samples and their time; nothing is told by the world. Within its target zone it never gives way. Units: metres, seconds. Frame: world.

#include "swirl/controller.hpp"

#include <limits>

namespace swirl {

class Yielding {
 public:
  /// Give-ways per stop, at most.
  static constexpr int kAttempts = 4;

  /// For agent `params`, in a run whose deadlock window is `deadlock_window` [s]: it waits min(4 s, 0.4 window)
  /// without `progress` [m] of new headway before it gives way, so that no window passes at rest while it still
  /// would. Headway is the path it has moved, each step projected on the direction of ug there, summed: going
  /// around an obstacle as a harmonic field leads counts, and backing off and coming back again does not.
  explicit Yielding(const AgentParams& params, double deadlock_window = 10.0, double progress = 0.05);

  /// Takes in one sample at `time` [s] from position `x`, with ug (the purpose field, unweighted) and the still
  /// marks of stillness.hpp already set in `sensing`, and returns the weight of ug for this step: +1, or -1 while
  /// the agent gives way.
  double observe(const Vec3& x, double time, const Vec3& ug, const Sensing& sensing);

  /// Takes in the command computed after observe() and the speed the body moves at over the step [m/s] (|u|
  /// itself, or a robot's after its braking form of the filter): whether the filter took most of it.
  void noteCommand(const Command& command, double moved_speed) {
    const Vec3 nominal = command.u - command.us;
    wedged_ = nominal.squaredNorm() > 0.0 && 4.0 * moved_speed < nominal.norm();
  }

  /// The weight observe() last returned (RK4's stages).
  double weight() const { return giving_way_ ? -1.0 : 1.0; }

  /// True while the agent gives way, or would once its wait is over: a still body stands close ahead and it has
  /// tries left. Until this is false, a standstill around it is no deadlock.
  bool mayGiveWay() const { return giving_way_ || (blocked_ && attempts_ < kAttempts); }

  /// How often it has given way so far, in all.
  int times() const { return times_; }

  /// How long give-way `k` (from 0) of a stop lasts for agent `id` [s]: 1 to 3 s, doubled for each of the first two.
  static double duration(int id, int k);

 private:
  int id_;
  double radius_;        ///< [m]
  Vec3 goal_;            ///< C_i [m]
  Vec3 flow_;            ///< a constant PRF's unit direction (its goal is a finish plane through C_i); else zero
  double target_radius_;  ///< T_i, eq. 3 [m]
  bool cooperative_;     ///< a non-cooperative agent never gives way
  double wait_;          ///< [s]
  double progress_;      ///< [m]
  Vec3 last_x_ = Vec3::Zero();
  Vec3 last_direction_ = Vec3::Zero();  ///< of ug at last_x_
  double headway_ = 0.0;                ///< summed since the start [m]
  double best_ = 0.0;                   ///< the most headway reached [m]
  double since_ = std::numeric_limits<double>::infinity();  ///< when it last gained new ground, or stopped giving way [s]
  double until_ = -std::numeric_limits<double>::infinity();  ///< it gives way until then [s]
  bool giving_way_ = false;
  bool wedged_ = false;   ///< the filter took over three quarters of the last command
  bool blocked_ = false;  ///< wedged, with a still body close ahead, at the last sample without new ground
  int attempts_ = 0;      ///< give-ways since it last gained new ground
  int times_ = 0;
};

}  // namespace swirl
