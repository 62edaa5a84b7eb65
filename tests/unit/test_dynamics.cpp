// Robots: the unicycle and the double integrator. Their limits hold at every step, their stopping distance is the
// path they really cover braking, they track a desired velocity, and, the property the braking filter exists for,
// a crowd of them with any commands never overlaps, step after step.
#include "swirl/dynamics.hpp"
#include "swirl/scenario.hpp"
#include "swirl/world_model.hpp"

#include "crowds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace swirl {
namespace {

using testing::crowd;
using testing::randomDirection;

AgentParams unicycle(double accel, double turn, double angular_accel, bool reverse = false) {
  AgentParams a;
  a.dynamics.kind = DynamicsKind::Unicycle;
  a.dynamics.max_acceleration = accel;
  a.dynamics.max_turn_rate = turn;
  a.dynamics.max_angular_acceleration = angular_accel;
  a.dynamics.reverse = reverse;
  return a;
}

AgentParams doubleIntegrator(double accel) {
  AgentParams a;
  a.dynamics.kind = DynamicsKind::DoubleIntegrator;
  a.dynamics.max_acceleration = accel;
  return a;
}

/// Brakes from `state` with the model's own command toward zero velocity, in free space, and returns the path.
double brakingPath(const AgentParams& a, MotionState state, double dt) {
  Vec3 x = Vec3::Zero();
  double path = 0.0;
  for (int k = 0; k < 100000 && (state.velocity.norm() > 0.0 || state.speed != 0.0); ++k)
    path += advance(a, actuate(a, state, Vec3::Zero(), Sensing{}, dt), dt, x, state).norm();
  return path;
}

TEST(Dynamics, TheStoppingDistanceIsThePathCoveredBraking) {
  for (double dt : {0.01, 0.05, 0.25})
    for (double speed : {0.0, 0.03, 0.7, 2.0}) {
      const AgentParams u = unicycle(1.5, 2.0, 4.0);
      MotionState s = initialMotion(u);
      s.speed = speed;
      s.velocity = Vec3(speed, 0, 0);
      EXPECT_NEAR(stoppingDistance(u, s, dt), brakingPath(u, s, dt), 1e-9) << "unicycle, dt " << dt;
      const AgentParams d = doubleIntegrator(1.5);
      MotionState v;
      v.velocity = speed * Vec3(0.6, 0.8, 0);
      EXPECT_NEAR(stoppingDistance(d, v, dt), brakingPath(d, v, dt), 1e-9) << "double integrator, dt " << dt;
    }
  EXPECT_EQ(stoppingDistance(AgentParams{}, MotionState{}, 0.1), 0.0);
}

TEST(Dynamics, TheWorldsBrakingCommandCoversTheStoppingDistance) {
  // What the world applies to a robot that did not answer: its path, braking on, is the stopping distance.
  for (double dt : {0.01, 0.05, 0.25}) {
    const AgentParams u = unicycle(1.5, 2.0, 4.0);
    MotionState s = initialMotion(u);
    s.speed = 0.9;
    s.turn_rate = 1.2;
    const double stop = stoppingDistance(u, s, dt);
    Vec3 x = Vec3::Zero();
    double path = 0.0;
    for (int k = 0; k < 1000; ++k) {
      const Vec3 c = brakingCommand(u, s, dt);
      EXPECT_EQ(actuationFault(u, s, c, dt), "") << "dt " << dt;
      path += std::abs(c.x()) * dt;
      advance(u, c, dt, x, s);
    }
    EXPECT_NEAR(path, stop, 1e-9);
    EXPECT_EQ(s.speed, 0.0);
    EXPECT_EQ(s.turn_rate, 0.0);
    const AgentParams d = doubleIntegrator(1.5);
    MotionState v;
    v.velocity = Vec3(0.6, -0.8, 0.1);
    const double stop_d = stoppingDistance(d, v, dt);
    Vec3 at = Vec3::Zero();
    double covered = 0.0;
    for (int k = 0; k < 1000; ++k) covered += advance(d, brakingCommand(d, v, dt), dt, at, v).norm();
    EXPECT_NEAR(covered, stop_d, 1e-9);
    EXPECT_EQ(v.velocity.norm(), 0.0);
  }
}

TEST(Dynamics, ACommandBeyondTheLimitsIsNamed) {
  const double dt = 0.1;
  const AgentParams u = unicycle(1.0, 2.0, 4.0);  // max_speed 1 (the default)
  MotionState s = initialMotion(u);
  s.speed = 0.5;
  EXPECT_EQ(actuationFault(u, s, Vec3(0.6, 0.4, 0), dt), "");
  EXPECT_NE(actuationFault(u, s, Vec3(0.7, 0, 0), dt).find("speed change in one step"), std::string::npos);
  EXPECT_NE(actuationFault(u, s, Vec3(0.5, 0.5, 0), dt).find("turn-rate change"), std::string::npos);
  s.speed = 0.0;
  EXPECT_NE(actuationFault(u, s, Vec3(-0.05, 0, 0), dt).find("reverse is false"), std::string::npos);
  EXPECT_NE(actuationFault(u, s, Vec3(0, 0, 1), dt).find("third component"), std::string::npos);
  const AgentParams d = doubleIntegrator(0.5);
  EXPECT_EQ(actuationFault(d, MotionState{}, Vec3(0.3, 0.4, 0), dt), "");
  EXPECT_NE(actuationFault(d, MotionState{}, Vec3(0.3, 0.41, 0), dt).find("acceleration"), std::string::npos);
  // Commands from actuate() itself always pass.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> any(-2.0, 2.0);
  for (const AgentParams& a : {u, d}) {
    MotionState m = initialMotion(a);
    Vec3 x = Vec3::Zero();
    for (int k = 0; k < 500; ++k) {
      const Vec3 c = actuate(a, m, Vec3(any(rng), any(rng), 0), Sensing{}, dt);
      ASSERT_EQ(actuationFault(a, m, c, dt), "") << modelName(a.dynamics.kind) << ", step " << k;
      advance(a, c, dt, x, m);
    }
  }
}

TEST(Dynamics, AUnicycleTurnsToTheDesiredVelocityAndTracksIt) {
  const double dt = 0.05;
  const AgentParams a = unicycle(1.0, 2.0, 4.0);
  MotionState s = initialMotion(a);  // facing +x
  const Vec3 desired(-0.3, 0.8, 0);  // behind it, to the left
  Vec3 x = Vec3::Zero();
  for (int k = 0; k < 400; ++k) {
    const Vec3 c = actuate(a, s, desired, Sensing{}, dt);
    EXPECT_GE(c.x(), 0.0) << "reverse is off";
    advance(a, c, dt, x, s);
  }
  EXPECT_NEAR(s.heading, std::atan2(0.8, -0.3), 1e-6);
  EXPECT_NEAR(s.speed, desired.norm(), 1e-6);
}

TEST(Dynamics, AUnicycleThatMayReverseBacksTowardAGoalBehindIt) {
  const double dt = 0.05;
  const AgentParams a = unicycle(1.0, 2.0, 4.0, true);
  MotionState s = initialMotion(a);
  Vec3 x = Vec3::Zero();
  for (int k = 0; k < 200; ++k) advance(a, actuate(a, s, Vec3(-0.5, 0.05, 0), Sensing{}, dt), dt, x, s);
  EXPECT_LT(s.speed, -0.4);
  EXPECT_NEAR(std::cos(s.heading), 1.0, 0.01);  // still facing +x, driving backwards
}

TEST(Dynamics, ADoubleIntegratorReachesTheDesiredVelocityAsFastAsItMay) {
  const double dt = 0.1;
  AgentParams a = doubleIntegrator(0.5);
  a.sensing_range = 10.0;  // so that the ring, half of which its stopping path may take, does not bound it here
  MotionState s;
  Vec3 x = Vec3::Zero();
  const Vec3 desired(1.0, -1.0, 0.5);
  int steps = 0;
  while ((s.velocity - desired).norm() > 1e-9 && steps < 1000) {
    const Vec3 c = actuate(a, s, desired, Sensing{}, dt);
    EXPECT_LE(c.norm(), 0.5);
    advance(a, c, dt, x, s);
    ++steps;
  }
  EXPECT_EQ(steps, static_cast<int>(std::ceil(desired.norm() / (0.5 * dt))));
}

/// A random motion model with random limits for agent `a` (unicycles in 2-D only).
void randomModel(AgentParams& a, int dimension, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int pick = static_cast<int>(unit(rng) * 3.0);
  a.max_speed = 0.2 + 5.0 * unit(rng);
  if (pick == 0) return;  // a single integrator among them
  if (pick == 1 && dimension == 2) {
    a.dynamics = unicycle(0.1 + 5.0 * unit(rng), 0.5 + 5.0 * unit(rng), 1.0 + 20.0 * unit(rng), unit(rng) < 0.5).dynamics;
    a.dynamics.heading = 6.3 * unit(rng);
  } else {
    a.dynamics = doubleIntegrator(0.1 + 5.0 * unit(rng)).dynamics;
  }
}

/// One ring width for the whole crowd: the braking guarantee needs every pair to sense each other (docs/design.md,
/// "Robots": a body with inertia cannot keep clear of one that does not see it).
void mutualSensing(AgentParams& a, double range) {
  a.sensing_range = range;
  a.weight.delta = range;
  a.target_radius = a.radius + range;
}

/// Mixed crowds of single integrators, unicycles and double integrators, driven for many steps by random desired
/// velocities (held for a random while, some of them many ring widths a step), every command checked against its
/// model's limits. Returns the number of steps at which two bodies overlapped or a body entered an obstacle, with
/// the first in `first`. `blind`: each agent is told that its neighbours stop at once (a stopping distance of 0), as
/// if the braking rule did not look at them.
int overlappingSteps(unsigned seed, bool blind, std::string& first) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int overlapping = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const int dimension = trial % 3 == 2 ? 3 : 2;
    const double dt = std::pow(10.0, -2.0 + 1.7 * unit(rng));
    Scenario s = crowd(rng, dimension, 2 + trial % 30, dt);
    for (AgentParams& a : s.agents) {
      randomModel(a, dimension, rng);
      mutualSensing(a, s.agents.front().sensing_range);
    }
    WorldModel world(s);
    for (const AgentParams& a : s.agents) EXPECT_GE(world.addAgent(a), 0);
    const auto& agents = world.agents();
    std::vector<Vec3> desired(agents.size(), Vec3::Zero()), command(agents.size()), last(agents.size());
    std::vector<Sensing> sensing;
    for (int step = 0; step < 80; ++step) {
      world.senseAll(sensing);
      for (std::size_t k = 0; k < agents.size(); ++k) {
        if (blind)
          for (NeighbourObservation& n : sensing[k].neighbours) n.stopping_distance = 0.0;
        if (unit(rng) < 0.2) desired[k] = 10.0 * unit(rng) * randomDirection(rng, dimension);
        const AgentParams& p = agents[k].params;
        last[k] = Vec3(agents[k].motion.speed, agents[k].motion.turn_rate, 0.0);
        command[k] = hasInertia(p) ? actuate(p, agents[k].motion, desired[k], sensing[k], dt)
                                   : safeVelocity(p, desired[k], sensing[k], dt);
        const DynamicsParams& d = p.dynamics;
        if (d.kind == DynamicsKind::DoubleIntegrator) {
          EXPECT_LE(command[k].norm(), d.max_acceleration);
        }
        if (d.kind == DynamicsKind::Unicycle) {
          if (!d.reverse) {
            EXPECT_GE(command[k].x(), 0.0);
          }
          EXPECT_LE(std::abs(command[k].x()), p.max_speed);
          EXPECT_LE(std::abs(command[k].y()), d.max_turn_rate);
          EXPECT_LE(std::abs(command[k].x() - last[k].x()), d.max_acceleration * dt * (1 + 1e-9));
          EXPECT_LE(std::abs(command[k].y() - last[k].y()), d.max_angular_acceleration * dt * (1 + 1e-9));
        }
      }
      // On the way, too: every body where its held command has it at a quarter, half and three quarters of the step.
      bool overlap = false;
      for (double part : {0.25, 0.5, 0.75}) {
        std::vector<Vec3> at(agents.size());
        for (std::size_t k = 0; k < agents.size(); ++k) {
          at[k] = agents[k].position;
          MotionState state = agents[k].motion;
          if (agents[k].moving()) advance(agents[k].params, command[k], part * dt, at[k], state);
        }
        for (std::size_t i = 0; i < agents.size(); ++i)
          for (std::size_t j = i + 1; j < agents.size(); ++j)
            overlap = overlap ||
                      (at[i] - at[j]).norm() - agents[i].params.radius - agents[j].params.radius < -1e-12;
      }
      if (overlap && first.empty()) first = "trial " + std::to_string(trial) + ", step " + std::to_string(step) + ", on the way";
      world.step(command, dt);
      for (std::size_t i = 0; i < agents.size(); ++i) {
        for (std::size_t j = i + 1; j < agents.size(); ++j) {
          const double gap = (agents[i].position - agents[j].position).norm() - agents[i].params.radius -
                             agents[j].params.radius;
          if (gap < -1e-12 && !overlap && first.empty())
            first = "trial " + std::to_string(trial) + ", step " + std::to_string(step) + ": agents " +
                    std::to_string(i) + " and " + std::to_string(j) + " overlap by " + std::to_string(-gap);
          overlap = overlap || gap < -1e-12;
        }
        for (const Obstacle& o : s.obstacles)
          overlap = overlap || nearestBoundary(o, agents[i].position).signed_distance - agents[i].params.radius < -1e-12;
      }
      overlapping += overlap;
    }
  }
  return overlapping;
}

TEST(Dynamics, NoStepOfAMixedCrowdMakesAnOverlap) {
  for (unsigned seed : {21u, 22u}) {
    std::string first;
    EXPECT_EQ(overlappingSteps(seed, false, first), 0) << "seed " << seed << ": " << first;
  }
}

TEST(Dynamics, BlindToTheNeighboursStoppingPathsACrowdOverlaps) {
  // The check above can fail: told that its neighbours stop at once, a robot takes half of a gap that their
  // stopping paths already take, and bodies collide.
  std::string first;
  EXPECT_GT(overlappingSteps(21, true, first), 0);
}

TEST(Dynamics, WithoutTheFilterACrowdCanOverlap) {
  // The same crowds with safety off collide.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  bool overlapped = false;
  for (int trial = 0; trial < 30 && !overlapped; ++trial) {
    Scenario s = crowd(rng, 2, 20, 0.1);
    for (AgentParams& a : s.agents) {
      randomModel(a, 2, rng);
      a.safety = false;
    }
    WorldModel world(s);
    for (const AgentParams& a : s.agents) world.addAgent(a);
    std::vector<Sensing> sensing;
    std::vector<Vec3> command(world.agents().size());
    for (int step = 0; step < 80; ++step) {
      world.senseAll(sensing);
      for (std::size_t k = 0; k < command.size(); ++k) {
        const AgentRecord& a = world.agents()[k];
        const Vec3 toward = (s.agents[(k + 1) % command.size()].start - a.position).normalized();
        command[k] = hasInertia(a.params) ? actuate(a.params, a.motion, 3.0 * toward, sensing[k], 0.1) : 3.0 * toward;
      }
      world.step(command, 0.1);
    }
    overlapped = world.overlaps() > 0;
  }
  EXPECT_TRUE(overlapped);
}

int lineOf(const std::string& text) {
  try {
    parseScenario(text, "robots.yaml");
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "robots.yaml");
    return e.line();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return -1;
}

std::string fieldOf(const std::string& text) {
  try {
    parseScenario(text, "robots.yaml");
  } catch (const ScenarioError& e) {
    return e.field() + " = " + e.value();
  }
  return "no error";
}

std::string scene(const std::string& dynamics, int dimension = 2, const std::string& run = "{dt: 0.05}") {
  return "dimension: " + std::to_string(dimension) + "\nrun: " + run +
         "\nagents:\n  - {id: 1, start: [0, 0" + (dimension == 3 ? ", 0" : "") + "], goal: [5, 0" +
         (dimension == 3 ? ", 0" : "") + "],\n     dynamics: " + dynamics + "}\n";
}

TEST(Dynamics, BadDynamicsNameTheFileTheLineAndTheField) {
  EXPECT_EQ(fieldOf(scene("{model: tank}")), "agents[0].dynamics.model = 'tank'");
  EXPECT_EQ(fieldOf(scene("{model: unicycle, max_turn_rate: 0}")), "agents[0].dynamics.max_turn_rate = '0'");
  EXPECT_EQ(fieldOf(scene("{model: double_integrator, max_acceleration: -1}")),
            "agents[0].dynamics.max_acceleration = '-1'");
  EXPECT_EQ(fieldOf(scene("{model: double_integrator, max_turn_rate: 2}")),
            "agents[0].dynamics.max_turn_rate = '2'");
  EXPECT_EQ(fieldOf(scene("{model: single_integrator, max_acceleration: 2}")),
            "agents[0].dynamics.max_acceleration = '2'");
  EXPECT_EQ(fieldOf(scene("{model: unicycle, reverse: maybe}")), "agents[0].dynamics.reverse = 'maybe'");
  EXPECT_EQ(fieldOf(scene("{model: unicycle}", 3)), "agents[0].dynamics.model = unicycle");
  EXPECT_EQ(fieldOf(scene("{model: double_integrator}", 2, "{dt: 0.05, integrator: rk4}")),
            "agents[0].dynamics.model = double_integrator");
  EXPECT_EQ(lineOf(scene("{model: double_integrator, max_turn_rate: 2}")), 5);
}

TEST(Dynamics, AnAgentOverridesTheDefaultModelsKeys) {
  const Scenario s = parseScenario(
      "run: {dt: 0.05}\nagent_defaults:\n  dynamics: {model: unicycle, max_turn_rate: 2}\n"
      "agents:\n  - {id: 1, start: [0, 0], goal: [5, 0], dynamics: {heading: 1.5}}\n"
      "  - {id: 2, start: [0, 5], goal: [5, 5], dynamics: {model: double_integrator, max_acceleration: 3}}\n",
      "robots.yaml");
  EXPECT_EQ(s.agents[0].dynamics.kind, DynamicsKind::Unicycle);
  EXPECT_EQ(s.agents[0].dynamics.max_turn_rate, 2.0);
  EXPECT_EQ(s.agents[0].dynamics.heading, 1.5);
  EXPECT_EQ(s.agents[1].dynamics.kind, DynamicsKind::DoubleIntegrator);
  EXPECT_EQ(s.agents[1].dynamics.max_turn_rate, kUnlimited);  // a new model starts from its own defaults
  EXPECT_EQ(s.agents[1].dynamics.max_acceleration, 3.0);
}

}  // namespace
}  // namespace swirl
