#include "swirl/yielding.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace swirl {

Yielding::Yielding(const AgentParams& params, double deadlock_window, double progress)
    : id_(params.id),
      radius_(params.radius),
      goal_(params.goal),
      flow_(finishDirection(params)),
      target_radius_(params.target_radius),
      cooperative_(params.cooperative),
      wait_(std::min(4.0, 0.4 * deadlock_window)),
      progress_(progress) {}

double Yielding::duration(int id, int k) {
  // A fraction in [0, 1) from (id, k): splitmix64's finaliser, so that neighbouring ids draw far apart.
  std::uint64_t z = static_cast<std::uint64_t>(static_cast<std::uint32_t>(id)) * 0x9E3779B97F4A7C15ULL +
                    static_cast<std::uint64_t>(k) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  const double fraction = static_cast<double>(z >> 11) * 0x1.0p-53;
  return (1.0 + 2.0 * fraction) * static_cast<double>(1 << std::min(k, 2));
}

double Yielding::observe(const Vec3& x, double time, const Vec3& ug, const Sensing& sensing) {
  // Backing off counts against the headway, and coming back only makes it up: neither is new ground.
  headway_ += (x - last_x_).dot(last_direction_);
  last_x_ = x;
  const double speed = ug.norm();
  last_direction_ = speed > 0.0 ? Vec3(ug / speed) : Vec3(Vec3::Zero());
  if (time < until_) return -1.0;
  if (giving_way_) {  // it has given way: a fresh wait from where it stops
    giving_way_ = false;
    since_ = time;
  }
  if (headway_ > best_ + progress_ || time < since_) {  // new ground (or the first sample): a fresh stop
    best_ = std::max(best_, headway_);
    since_ = time;
    attempts_ = 0;
    blocked_ = false;
    return 1.0;
  }
  // Within its target zone T_i (eq. 3) it settles at its goal, and a non-cooperative agent never gives way.
  blocked_ = false;
  if (!cooperative_ || !wedged_ || speed <= 0.0 || goalDistance(goal_, flow_, x) <= target_radius_) return 1.0;
  for (const NeighbourObservation& n : sensing.neighbours)
    blocked_ = blocked_ ||
               (n.still && n.offset.dot(ug) > 0.0 && n.offset.norm() - n.radius - radius_ <= 0.5 * radius_);
  if (!blocked_ || attempts_ >= kAttempts || time - since_ < wait_) return 1.0;
  until_ = time + duration(id_, attempts_++);
  ++times_;
  giving_way_ = true;
  return -1.0;
}

}  // namespace swirl
