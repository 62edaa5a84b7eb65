#include "swirl/stillness.hpp"

#include <cmath>

namespace swirl {

const StillnessMemory::Remembered* StillnessMemory::find(const Vec3& place, double radius) const {
  for (const Remembered& r : bodies_)
    if (r.radius == radius && (r.anchor - place).norm() <= tolerance_) return &r;
  return nullptr;
}

void StillnessMemory::observe(const Vec3& x, double time, const Vec3& ug, const Vec3& axis, Sensing& sensing) {
  next_.clear();
  for (NeighbourObservation& n : sensing.neighbours) {
    const Vec3 place = x + n.offset;
    const Remembered* r = find(place, n.radius);
    next_.push_back(r ? *r : Remembered{place, n.radius, time, 0});
  }
  // Choose a side for each body that has just become still.
  for (std::size_t k = 0; k < next_.size(); ++k) {
    Remembered& r = next_[k];
    if (r.sense != 0 || time - r.since < still_after_) continue;
    const Vec3 d = x - r.anchor;  // x_i - x_j
    const Vec3 tangent = circulate(axis, d);
    Vec3 guide = ug.norm() > 0.0 ? Vec3(ug.normalized()) : Vec3(Vec3::Zero());
    for (const BoundaryObservation& b : sensing.boundary) guide += b.normal;  // away from the walls
    for (std::size_t o = 0; o < next_.size(); ++o) {                         // and from the other still bodies
      const Vec3 away = x - next_[o].anchor;
      if (o != k && time - next_[o].since >= still_after_ && away.norm() > 0.0) guide += away.normalized();
    }
    r.sense = tangent.dot(guide) < 0.0 ? -1 : 1;
  }
  for (std::size_t k = 0; k < next_.size(); ++k) sensing.neighbours[k].sense = next_[k].sense != 0 ? next_[k].sense : 1;
  bodies_.swap(next_);
}

void StillnessMemory::mark(const Vec3& x, Sensing& sensing) const {
  for (NeighbourObservation& n : sensing.neighbours) {
    const Remembered* r = find(x + n.offset, n.radius);
    n.sense = r && r->sense != 0 ? r->sense : 1;
  }
}

}  // namespace swirl
