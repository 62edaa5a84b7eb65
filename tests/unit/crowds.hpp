#pragma once
// Random crowds for the safety property tests: bodies in a box, some exactly touching, none overlapping, around a
// few convex obstacles.
#include "swirl/controller.hpp"
#include "swirl/scenario.hpp"
#include "swirl/world_model.hpp"

#include <cmath>
#include <random>

namespace swirl::testing {

inline Vec3 randomDirection(std::mt19937& rng, int dimension) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 v(g(rng), g(rng), dimension == 3 ? g(rng) : 0.0);
  return v.norm() > 1e-9 ? Vec3(v.normalized()) : Vec3(Vec3::UnitX());
}

/// Random bodies in a box, some of them exactly touching, none overlapping, around a few convex obstacles.
inline Scenario crowd(std::mt19937& rng, int dimension, int n, double dt) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scenario s;
  s.dimension = dimension;
  const double side = 2.0 + 1.5 * std::sqrt(static_cast<double>(n));
  s.workspace_min = Vec3::Constant(-side - 10);
  s.workspace_max = Vec3::Constant(side + 10);
  if (dimension == 2) s.workspace_min.z() = s.workspace_max.z() = 0.0;
  s.run.dt = dt;
  s.obstacles.push_back(Sphere{Vec3(0.3 * side, 0, 0), 0.5 + unit(rng)});
  Box box;
  box.min = Vec3(-0.6 * side, -0.5 * side, dimension == 3 ? -1.0 : -1.0);
  box.max = box.min + Vec3(1.0 + unit(rng), 1.0 + unit(rng), 2.0);
  s.obstacles.push_back(box);
  s.obstacles.push_back(HalfSpace{Vec3(0, -side, 0), Vec3::UnitY()});
  std::vector<AgentParams> placed;
  const auto clear = [&](const Vec3& x, double r) {
    for (const Obstacle& o : s.obstacles)
      if (ballHitsObstacle(o, x, r)) return false;
    for (const AgentParams& p : placed)
      if ((p.start - x).norm() < p.radius + r) return false;
    return true;
  };
  for (int tries = 0; static_cast<int>(placed.size()) < n && tries < 100 * n; ++tries) {
    AgentParams a;
    a.id = static_cast<int>(placed.size());
    a.radius = 0.2 + 0.8 * unit(rng);
    a.sensing_range = 0.3 + 2.0 * unit(rng);
    a.target_radius = a.radius + a.sensing_range;
    a.weight.delta = a.sensing_range;
    a.crf.kr = 5.0 * unit(rng);
    a.crf.kt = 5.0 * unit(rng);
    a.cooperative = true;
    a.purpose.kg = 5.0 * unit(rng);
    a.purpose.max_speed = 0.1 + 20.0 * unit(rng);  // up to many ring widths per step: the cap must hold
    a.guard.gain = 50.0 * unit(rng);
    if (!placed.empty() && unit(rng) < 0.4) {  // exactly touching a body placed before
      const AgentParams& other = placed[static_cast<std::size_t>(unit(rng) * static_cast<double>(placed.size()))];
      a.start = other.start + (other.radius + a.radius) * randomDirection(rng, dimension);
    } else {
      a.start = side * Vec3(2 * unit(rng) - 1, 2 * unit(rng) - 1, dimension == 3 ? 2 * unit(rng) - 1 : 0.0);
    }
    a.goal = 3.0 * side * randomDirection(rng, dimension);
    if (dimension == 3) a.crf.axis = randomDirection(rng, 3);
    if (!clear(a.start, a.radius)) continue;
    placed.push_back(a);
  }
  s.agents = placed;
  return s;
}

/// Every agent's velocity for one step of s.run.dt through the safety filter, from what it senses in `world`: the
/// filtered form of a random nominal command of up to 50 m/s (`random_nominal`), or the controller's command.
inline std::vector<Vec3> filteredVelocities(const WorldModel& world, const Scenario& s, bool random_nominal,
                                            std::mt19937& rng) {
  std::vector<Sensing> sensing;
  world.senseAll(sensing);
  const auto& agents = world.agents();
  std::vector<Vec3> velocity(agents.size(), Vec3::Zero());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t k = 0; k < agents.size(); ++k) {
    if (random_nominal) {
      const Vec3 nominal = 50.0 * unit(rng) * randomDirection(rng, s.dimension);
      velocity[k] = safeVelocity(agents[k].params, nominal, sensing[k], s.run.dt);
    } else {
      velocity[k] = computeCommand(agents[k].params, agents[k].position, sensing[k], nullptr, s.run.dt).u;
    }
  }
  return velocity;
}

}  // namespace swirl::testing
