#pragma once
// The world's proximity engine: FCL's dynamic AABB tree answers which agents may see each other and which
// obstacles may come within an agent's reach. No FCL type appears here (pimpl, as Drake's ProximityEngine).
// FCL gives the candidates; swirl's exact geometry (common/geometry.hpp) then decides what the ring sees and
// what is a contact, so the distributed run senses exactly what the in-process run does.

#include "swirl/sensing.hpp"

#include <memory>
#include <vector>

namespace swirl {

class FclProximity : public ProximityEngine {
 public:
  explicit FclProximity(const std::vector<Obstacle>& obstacles);
  ~FclProximity() override;
  FclProximity(const FclProximity&) = delete;
  FclProximity& operator=(const FclProximity&) = delete;

  /// One refit of the body tree, then the body-body and body-obstacle candidates.
  void query(const std::vector<Body>& bodies, ProximityAnswer& out) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swirl
