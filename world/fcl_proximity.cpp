#include "swirl/proximity.hpp"

#include "swirl/fcl_shapes.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/sphere.h>

#include <algorithm>
#include <cstdint>

namespace swirl {
namespace {

using Object = fcl::CollisionObjectd;

std::intptr_t indexOf(const Object* o) { return reinterpret_cast<std::intptr_t>(o->getUserData()); }

}  // namespace

struct FclProximity::Impl {
  std::vector<std::unique_ptr<Object>> obstacle_objects;
  fcl::DynamicAABBTreeCollisionManagerd obstacles;
  std::vector<std::unique_ptr<Object>> body_objects;
  fcl::DynamicAABBTreeCollisionManagerd bodies;
  std::vector<std::shared_ptr<fcl::Sphered>> shapes;
  std::vector<int> walls;
  PairFinder pair_finder;  // body pairs, with buffers kept between steps

  /// Puts every body in the tree as a sphere of its reach (radius + sensing range).
  void update(const std::vector<Body>& in) {
    if (in.size() != body_objects.size()) {
      bodies.clear();
      body_objects.clear();
      shapes.clear();
      std::vector<Object*> raw;
      for (std::size_t i = 0; i < in.size(); ++i) {
        shapes.push_back(std::make_shared<fcl::Sphered>(1.0));
        body_objects.push_back(std::make_unique<Object>(shapes.back()));
        body_objects.back()->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
        raw.push_back(body_objects.back().get());
      }
      place(in);
      bodies.registerObjects(raw);
      bodies.setup();
      return;
    }
    place(in);
    bodies.update();
  }

  void place(const std::vector<Body>& in) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      const double reach = in[i].radius + in[i].sensing_range;
      if (shapes[i]->radius != reach) {
        shapes[i]->radius = reach;
        shapes[i]->computeLocalAABB();  // the object's AABB is built from the shape's local one
      }
      body_objects[i]->setTranslation(in[i].position);
      body_objects[i]->computeAABB();
    }
  }
};

FclProximity::FclProximity(const std::vector<Obstacle>& obstacles) : impl_(std::make_unique<Impl>()) {
  std::vector<Object*> raw;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    // A wall's AABB is infinite, which FCL's tree cannot hold (it crashes building it); walls are candidates
    // for every body instead, and the exact test decides.
    if (std::holds_alternative<HalfSpace>(obstacles[k])) {
      impl_->walls.push_back(static_cast<int>(k));
      continue;
    }
    const FclPlaced placed = fclObstacle(obstacles[k]);
    impl_->obstacle_objects.push_back(std::make_unique<Object>(placed.geometry, placed.pose));
    // Obstacles carry -(k + 1), bodies their index i >= 0, so a callback can tell them apart.
    impl_->obstacle_objects.back()->setUserData(reinterpret_cast<void*>(-static_cast<std::intptr_t>(k) - 1));
    impl_->obstacle_objects.back()->computeAABB();
    raw.push_back(impl_->obstacle_objects.back().get());
  }
  impl_->obstacles.registerObjects(raw);
  impl_->obstacles.setup();
}

FclProximity::~FclProximity() = default;

void FclProximity::query(const std::vector<Body>& bodies, ProximityAnswer& out) {
  // Body pairs: the linear spatial hash of common/sensing.hpp, measured faster than the dynamic tree's
  // self-collision (docs/performance.md). Body-obstacle pairs: FCL's trees, with FCL's geometry.
  impl_->pair_finder.find(bodies, out.pairs);
  if (impl_->obstacle_objects.empty()) {
    out.obstacles.resize(bodies.size());
    for (auto& list : out.obstacles) list = impl_->walls;
    return;
  }
  impl_->update(bodies);

  out.obstacles.resize(bodies.size());
  for (auto& list : out.obstacles) list = impl_->walls;  // keeps each list's storage
  // Each obstacle against the body tree: measured faster than FCL's tree-against-tree descent (the obstacles
  // are few and the bodies many).
  for (const auto& object : impl_->obstacle_objects)
    impl_->bodies.collide(object.get(), &out.obstacles, [](Object* a, Object* b, void* data) {
      std::intptr_t body = indexOf(a), obstacle = indexOf(b);
      if (body < 0) std::swap(body, obstacle);
      if (body < 0 || obstacle >= 0) return false;  // not a body-obstacle pair
      (*static_cast<std::vector<std::vector<int>>*>(data))[static_cast<std::size_t>(body)].push_back(
          static_cast<int>(-obstacle - 1));
      return false;
    });
  for (auto& list : out.obstacles) std::sort(list.begin(), list.end());
}

}  // namespace swirl
