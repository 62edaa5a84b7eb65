#include "swirl/yielding.hpp"

#include <algorithm>
#include <cstdint>

namespace swirl {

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
  headway_ += (x - last_x_).dot(last_direction_);
  last_x_ = x;
  giving_way_ = time < until_;
  last_direction_ = giving_way_ || ug.squaredNorm() <= 0.0 ? Vec3(Vec3::Zero()) : Vec3(ug.normalized());
  if (giving_way_) return -1.0;
  if (headway_ > best_ + progress_ || time < since_) {  // headway, or the first sample after giving way: a fresh wait
    best_ = headway_;
    since_ = time;
    return 1.0;
  }
  if (time - since_ < wait_ || ug.squaredNorm() <= 0.0) return 1.0;
  bool still_ahead = false;
  for (const NeighbourObservation& n : sensing.neighbours)
    still_ahead = still_ahead || (n.still && n.offset.dot(ug) > 0.0 &&
                                  n.offset.norm() - n.radius - radius_ <= 0.5 * radius_);
  if (!still_ahead) return 1.0;
  until_ = time + duration(id_, times_++);
  since_ = std::numeric_limits<double>::infinity();  // a fresh wait once it stops giving way
  giving_way_ = true;
  last_direction_ = Vec3::Zero();
  return -1.0;
}

}  // namespace swirl
