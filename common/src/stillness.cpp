#include "swirl/stillness.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace swirl {

const StillnessMemory::Remembered* StillnessMemory::find(const Vec3& place, double radius, std::size_t hint) const {
  const auto here = [&](const Remembered& r) { return r.radius == radius && (r.anchor - place).norm() <= tolerance_; };
  if (hint < bodies_.size() && here(bodies_[hint])) return &bodies_[hint];  // the lists keep their order, mostly
  for (const Remembered& r : bodies_)
    if (here(r)) return &r;
  return nullptr;
}

StillnessMemory::Ways StillnessMemory::waysAround(std::size_t k, const Vec3& x, double time, const Vec3& ug,
                                                  const Vec3& axis, const Sensing& sensing) const {
  const Remembered& body = next_[k];
  const Vec3 d = x - body.anchor;  // x_i - x_j
  const Vec3 t = circulate(axis, d);
  Ways ways;
  if (d.norm() <= 0.0 || t.norm() <= 1e-12 * d.norm()) return ways;
  // Angles on the circle the agent's centre follows around the body in contact, in the plane of d and eq. 16's
  // tangent: 0 where the agent is, increasing along the tangent (the common sense, +1).
  const Vec3 e1 = d.normalized(), e2 = t.normalized();
  const auto angle = [&](const Vec3& v) { return std::atan2(v.dot(e2), v.dot(e1)); };
  const double reach = body.extent + own_radius_;
  const double exit = ug.dot(e1) * ug.dot(e1) + ug.dot(e2) * ug.dot(e2) > 0.0 ? angle(ug) : M_PI;
  const double ahead = exit >= 0.0 ? exit : exit + 2.0 * M_PI;  // how far the common sense goes to the exit
  const double behind = exit <= 0.0 ? exit : exit - 2.0 * M_PI;  // and the other way (negative)
  // Blocks the part of the circle where cos(angle - centre) > c: where the agent's disc would meet a blocker.
  const auto block = [&](double centre, double c) {
    if (c >= 1.0) return;
    if (c <= -1.0) {
      ways.open = {false, false};
      return;
    }
    const double half = std::acos(c), from = centre - half, to = centre + half;
    const bool here = from < 0.0 && to > 0.0;  // the agent touches it: it blocks only the way toward it
    for (double shift : {-2.0 * M_PI, 0.0, 2.0 * M_PI}) {
      if (here && shift == 0.0) {
        ways.open[centre > 0.0 ? 0 : 1] = false;
        continue;
      }
      if (from + shift < ahead && to + shift > 0.0) ways.open[0] = false;
      if (from + shift < 0.0 && to + shift > behind) ways.open[1] = false;
    }
  };
  for (const BoundaryObservation& b : sensing.boundary) {  // the obstacle lies behind its tangent plane at p
    const Vec3 inward = -b.normal;
    const double in_plane = std::hypot(inward.dot(e1), inward.dot(e2));
    if (in_plane <= 1e-12) continue;
    const double clearance = b.normal.dot(body.anchor - (x + b.offset));  // body centre to the plane
    block(angle(inward), (clearance - own_radius_) / (reach * in_plane));
  }
  for (std::size_t o = 0; o < next_.size(); ++o) {
    if (o == k || !isStill(next_[o], time)) continue;
    const Vec3 between = next_[o].anchor - body.anchor;
    const double apart = std::hypot(between.dot(e1), between.dot(e2));
    if (apart <= 0.0) continue;
    const double touch = next_[o].extent + own_radius_;
    block(angle(between), (reach * reach + apart * apart - touch * touch) / (2.0 * reach * apart));
  }
  return ways;
}

int StillnessMemory::chooseSide(std::size_t k, const Vec3& x, double time, const Vec3& ug, const Vec3& axis,
                                const Sensing& sensing) const {
  const Ways ways = waysAround(k, x, time, ug, axis, sensing);
  if (ways.open[0] != ways.open[1]) return ways.open[0] ? 1 : -1;
  if (next_[k].sense != 0) return next_[k].sense;  // nothing new seen: the choice stands
  // Both open (or both closed), the first time: the common sense. A jam of living agents looks still too, and there
  // the common sense keeps the crowd's circulation whole (docs/design.md).
  return 1;
}

void StillnessMemory::observe(const Vec3& x, double time, const Vec3& ug, const Vec3& axis, Sensing& sensing) {
  next_.clear();
  for (std::size_t k = 0; k < sensing.neighbours.size(); ++k) {
    const NeighbourObservation& n = sensing.neighbours[k];
    const Vec3 place = x + n.offset;
    const Remembered* r = find(place, n.radius, k);
    const double extent = n.contact >= 0 ? sensing.contacts[n.contact].contact_radius : n.radius;
    next_.push_back(r ? *r : Remembered{place, n.radius, extent, time, 0});
  }
  for (std::size_t k = 0; k < next_.size(); ++k)  // a side for each still body, changed only when it is seen closed
    if (isStill(next_[k], time)) next_[k].sense = chooseSide(k, x, time, ug, axis, sensing);
  for (std::size_t k = 0; k < next_.size(); ++k) {
    sensing.neighbours[k].still = next_[k].sense != 0;
    sensing.neighbours[k].sense = next_[k].sense != 0 ? next_[k].sense : 1;
  }
  bodies_.swap(next_);
}

void StillnessMemory::mark(const Vec3& x, Sensing& sensing) const {
  for (std::size_t k = 0; k < sensing.neighbours.size(); ++k) {
    NeighbourObservation& n = sensing.neighbours[k];
    const Remembered* r = find(x + n.offset, n.radius, k);
    n.still = r && r->sense != 0;
    n.sense = n.still ? r->sense : 1;
  }
}

}  // namespace swirl
