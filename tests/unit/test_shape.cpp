// The exact nearest points of body outlines (shape.hpp), against closed forms and against dense sampling.
#include "swirl/shape.hpp"

#include "swirl/dynamics.hpp"
#include "swirl/safety.hpp"
#include "swirl/scenario.hpp"
#include "swirl/sensing.hpp"
#include "swirl/world_model.hpp"

#include "crowds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace swirl {
namespace {

constexpr double kPi = 3.14159265358979323846;

ShapeParams capsule(double radius, double length) { return {ShapeKind::Capsule, radius, length, 0.0}; }
ShapeParams box(double length, double width) { return {ShapeKind::Box, 0.0, length, width}; }
const ShapeParams kDisc{};

/// The distance of point p from the outline's core (0 inside it), from the edges alone.
double distanceToCore(const Vec3& p, const Outline& o) {
  bool inside = o.count >= 3;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < o.count; ++k) {
    const Vec3 a = o.core[k], b = o.core[(k + 1) % o.count], e = b - a;
    const double t = e.squaredNorm() > 0 ? std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * e)).norm());
    if (e.x() * (p - a).y() - e.y() * (p - a).x() < 0) inside = false;
  }
  return inside ? 0.0 : best;
}

/// The outlines' distance, sampling a's core boundary about `step` apart against b's core exactly: for cores
/// apart, the distance of the outlines is that of the cores less both roundings.
double sampledDistance(const Outline& a, const Outline& b, double step) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < a.count; ++k) {
    const Vec3 p = a.core[k], q = a.core[(k + 1) % a.count];
    const int n = std::max(1, static_cast<int>(std::ceil((q - p).norm() / step)));
    for (int s = 0; s <= n; ++s) best = std::min(best, distanceToCore(p + (q - p) * (double(s) / n), b));
  }
  return best - a.rounding - b.rounding;
}

TEST(Shape, TwoDiscsAreApartByTheirCentresLessTheirRadii) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5), r(0.1, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Vec3 xa(u(rng), u(rng), 0), xb(u(rng), u(rng), 0);
    const double ra = r(rng), rb = r(rng);
    const NearestPoints n = nearestPoints(outlineOf(kDisc, ra, xa, 0.0), outlineOf(kDisc, rb, xb, 1.0));
    const double centres = (xb - xa).norm();
    if (centres <= 0.0) continue;
    EXPECT_NEAR(n.gap, centres - ra - rb, 1e-12);
    EXPECT_NEAR((n.normal - (xb - xa) / centres).norm(), 0.0, 1e-12);
    EXPECT_NEAR((n.on_a - (xa + ra * n.normal)).norm(), 0.0, 1e-12);
  }
}

TEST(Shape, ClosedFormsForCapsulesAndBoxes) {
  // Two parallel capsules one above the other: their gap is the offset less both radii.
  NearestPoints n = nearestPoints(outlineOf(capsule(0.2, 2.0), 0, Vec3(0, 0, 0), 0.0),
                                  outlineOf(capsule(0.2, 2.0), 0, Vec3(0.5, 1.0, 0), 0.0));
  EXPECT_NEAR(n.gap, 0.6, 1e-12);
  EXPECT_NEAR((n.normal - Vec3::UnitY()).norm(), 0.0, 1e-12);
  // End to end along x: the segments' ends are 3 - 2 apart.
  n = nearestPoints(outlineOf(capsule(0.2, 2.0), 0, Vec3(0, 0, 0), 0.0),
                    outlineOf(capsule(0.3, 2.0), 0, Vec3(3, 0, 0), kPi));
  EXPECT_NEAR(n.gap, 1.0 - 0.5, 1e-12);
  // Two unit boxes 4 apart along y are 3 apart (a case FCL's libccd distance gets wrong, 3.16).
  n = nearestPoints(outlineOf(box(1, 1), 0, Vec3(0, 4, 0), 0.0), outlineOf(box(1, 1), 0, Vec3::Zero(), 0.0));
  EXPECT_NEAR(n.gap, 3.0, 1e-12);
  EXPECT_NEAR((n.normal + Vec3::UnitY()).norm(), 0.0, 1e-12);
  // A box turned 45 degrees points a corner at a disc on the x axis.
  n = nearestPoints(outlineOf(box(2, 2), 0, Vec3::Zero(), kPi / 4), outlineOf(kDisc, 0.5, Vec3(3, 0, 0), 0.0));
  EXPECT_NEAR(n.gap, 3.0 - std::sqrt(2.0) - 0.5, 1e-12);
}

TEST(Shape, OverlapsHaveANegativeGap) {
  // Crossed capsules: the cores cross, so the depth is at least both radii.
  NearestPoints n = nearestPoints(outlineOf(capsule(0.1, 2.0), 0, Vec3::Zero(), 0.0),
                                  outlineOf(capsule(0.1, 2.0), 0, Vec3::Zero(), kPi / 2));
  EXPECT_LE(n.gap, -0.2);
  // A disc whose centre is inside a box.
  n = nearestPoints(outlineOf(box(2, 1), 0, Vec3::Zero(), 0.0), outlineOf(kDisc, 0.1, Vec3(0.6, 0.3, 0), 0.0));
  EXPECT_NEAR(n.gap, -(0.5 - 0.3) - 0.1, 1e-12);  // the nearest side is y = 0.5
  EXPECT_NEAR((n.normal - Vec3::UnitY()).norm(), 0.0, 1e-12);
  // Rounded parts overlapping while the cores stay apart: an exact depth along the line of the cores.
  n = nearestPoints(outlineOf(capsule(0.5, 1.0), 0, Vec3::Zero(), 0.0),
                    outlineOf(capsule(0.5, 1.0), 0, Vec3(0, 0.8, 0), 0.0));
  EXPECT_NEAR(n.gap, -0.2, 1e-12);
}

TEST(Shape, RandomOutlinesAgreeWithDenseSampling) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> place(-2.5, 2.5), turn(-kPi, kPi), size(0.1, 1.5);
  std::uniform_int_distribution<int> kind(0, 2);
  const auto draw = [&]() {
    switch (kind(rng)) {
      case 0: return ShapeParams{};
      case 1: return capsule(size(rng) / 2, size(rng));
      default: return box(size(rng), size(rng));
    }
  };
  int apart = 0;
  for (int k = 0; k < 300; ++k) {
    const ShapeParams sa = draw(), sb = draw();
    const Outline a = outlineOf(sa, size(rng) / 2, Vec3(place(rng), place(rng), 0), turn(rng));
    const Outline b = outlineOf(sb, size(rng) / 2, Vec3(place(rng), place(rng), 0), turn(rng));
    const NearestPoints n = nearestPoints(a, b);
    const NearestPoints m = nearestPoints(b, a);
    if (n.gap <= 0.0) continue;
    EXPECT_EQ(n.gap, m.gap) << k;  // both sides see the same gap, and opposite normals
    EXPECT_NEAR((n.normal + m.normal).norm(), 0.0, 1e-9) << k;
    ++apart;
    const double step = 0.001;
    const double sampled = sampledDistance(a, b, step);
    EXPECT_GE(sampled, n.gap - 1e-9) << k;  // nothing on the outlines is closer
    EXPECT_LE(sampled, n.gap + step) << k;  // and the sampling finds about the same
    EXPECT_NEAR((n.on_b - n.on_a).norm(), n.gap, 1e-9) << k;
    EXPECT_NEAR((n.on_b - n.on_a).normalized().dot(n.normal), 1.0, 1e-9) << k;
  }
  EXPECT_GT(apart, 100);
}

TEST(Shape, OutlinesAgainstObstacles) {
  // A capsule lying along x above the wall y = -1 (free space above): its cap reaches y = -0.3.
  const Outline c = outlineOf(capsule(0.2, 2.0), 0, Vec3(0, -0.1, 0), kPi / 6);
  NearestPoints n = nearestPoints(c, Obstacle{HalfSpace{Vec3(0, -1, 0), Vec3::UnitY()}});
  EXPECT_NEAR(n.gap, -0.1 - std::sin(kPi / 6) - 0.2 + 1.0, 1e-12);
  EXPECT_NEAR((n.normal + Vec3::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(n.on_b.y(), -1.0, 1e-12);
  // A disc against every obstacle kind agrees with the nearest boundary point of its centre.
  const std::vector<Obstacle> obstacles = {Sphere{Vec3(3, 0, 0), 1.0}, Box{Vec3(-1, 2, -1), Vec3(1, 3, 1)},
                                           ConvexPolygon{{Vec3(-3, -3, 0), Vec3(-2, -3, 0), Vec3(-2.5, -2, 0)}},
                                           HalfSpace{Vec3(0, -5, 0), Vec3::UnitY()}};
  for (const Obstacle& o : obstacles) {
    const Vec3 x(0.2, 0.4, 0);
    const BoundaryQuery q = nearestBoundary(o, x);
    n = nearestPoints(outlineOf(kDisc, 0.3, x, 0.0), o);
    EXPECT_NEAR(n.gap, q.signed_distance - 0.3, 1e-12);
    EXPECT_NEAR((n.on_b - q.point).norm(), 0.0, 1e-12);
    EXPECT_NEAR((n.normal + q.normal).norm(), 0.0, 1e-12);
  }
}

TEST(Shape, BoundingAndContactRadii) {
  EXPECT_DOUBLE_EQ(boundingRadius(capsule(0.3, 1.0), 9.0), 0.8);
  EXPECT_DOUBLE_EQ(boundingRadius(box(0.6, 0.8), 9.0), 0.5);
  EXPECT_DOUBLE_EQ(boundingRadius(kDisc, 0.4), 0.4);
  EXPECT_DOUBLE_EQ(contactRadius(box(0.6, 0.8), 9.0), 0.3);
  EXPECT_DOUBLE_EQ(contactRadius(capsule(0.3, 1.0), 9.0), 0.3);
}


std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "carts.yaml");
  } catch (const ScenarioError& e) {
    return e.field() + " = " + e.value() + " (line " + std::to_string(e.line()) + ")";
  }
  return "no error";
}

std::string cart(const std::string& shape, int dimension = 2, const std::string& extra = "") {
  const std::string z = dimension == 3 ? ", 0" : "";
  return "dimension: " + std::to_string(dimension) + "\nagents:\n  - {id: 1, start: [0, 0" + z + "], goal: [5, 0" + z +
         "],\n     shape: " + shape + extra + "}\n";
}

TEST(Shape, TheScenarioGivesShapesAndTheirBoundingRadius) {
  const Scenario s = parseScenario(
      "agent_defaults: {shape: {type: capsule, radius: 0.3, length: 1.0}}\n"
      "agents:\n  - {id: 1, start: [0, 0], goal: [5, 0]}\n"
      "  - {id: 2, start: [0, 3], goal: [5, 3], shape: {length: 2.0, heading: 0.5}}\n"
      "  - {id: 3, start: [0, 6], goal: [5, 6], shape: {type: box, length: 0.6, width: 0.8}}\n"
      "  - {id: 4, start: [0, 9], goal: [5, 9], radius: 0.4, shape: {type: disc}}\n",
      "carts.yaml");
  EXPECT_EQ(s.agents[0].shape.kind, ShapeKind::Capsule);
  EXPECT_DOUBLE_EQ(s.agents[0].radius, 0.8);
  EXPECT_DOUBLE_EQ(s.agents[1].radius, 1.3);  // the default capsule, longer
  EXPECT_DOUBLE_EQ(s.agents[1].shape.heading, 0.5);
  EXPECT_DOUBLE_EQ(s.agents[2].radius, 0.5);
  EXPECT_DOUBLE_EQ(s.agents[3].radius, 0.4);
  EXPECT_DOUBLE_EQ(s.agents[0].target_radius, 0.8 + s.agents[0].sensing_range);
}

TEST(Shape, BadShapesNameTheFileTheLineAndTheField) {
  EXPECT_EQ(errorOf(cart("{type: blob}")), "agents[0].shape.type = 'blob' (line 4)");
  EXPECT_EQ(errorOf(cart("{type: capsule, radius: 0.3}")), "agents[0].shape.length = {type: capsule, radius: 0.3} (line 4)");
  EXPECT_EQ(errorOf(cart("{type: capsule, radius: 0.3, length: 0}")), "agents[0].shape.length = '0' (line 4)");
  EXPECT_EQ(errorOf(cart("{type: box, length: 1, width: 1, radius: 2}")), "agents[0].shape.radius = '2' (line 4)");
  EXPECT_EQ(errorOf(cart("{type: capsule, radius: 0.3, length: 1}", 3)), "agents[0].shape.type = 'capsule' (line 4)");
  EXPECT_EQ(errorOf(cart("{type: box, length: 1, width: 1}", 2, ", radius: 0.5")), "agents[0].radius = '0.5' (line 4)");
  // A long box across another agent's start overlaps it, though their centres are 1.5 apart.
  EXPECT_EQ(errorOf("agents:\n  - {id: 1, start: [0, 0], goal: [5, 0], shape: {type: box, length: 4, width: 0.2}}\n"
                    "  - {id: 2, start: [1.5, 0.3], goal: [5, 3], radius: 0.2}\n"),
            "agents[1].start = [1.5, 0.3] (line 3)");
  // And a capsule along a wall keeps clear of it where its bounding disc would not.
  EXPECT_EQ(errorOf("obstacles: [{type: wall, point: [0, -0.5], normal: [0, 1]}]\n"
                    "agents:\n  - {id: 1, start: [0, 0], goal: [5, 0], shape: {type: capsule, radius: 0.3, length: 2}}\n"),
            "no error");
}

/// A random crowd of discs, capsules and boxes with fixed headings, apart (some by less than 1e-6 m), around a
/// disc, a box and a wall.
Scenario shapedCrowd(std::mt19937& rng, int n, double dt) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scenario s;
  const double side = 3.0 + 2.0 * std::sqrt(static_cast<double>(n));
  s.workspace_min = Vec3(-side - 10, -side - 10, 0);
  s.workspace_max = Vec3(side + 10, side + 10, 0);
  s.run.dt = dt;
  s.obstacles = {Sphere{Vec3(0.3 * side, 0, 0), 0.5 + unit(rng)},
                 Box{Vec3(-0.6 * side, -0.5 * side, -1), Vec3(-0.6 * side + 1 + unit(rng), -0.5 * side + 1 + unit(rng), 1)},
                 HalfSpace{Vec3(0, -side, 0), Vec3::UnitY()}};
  std::vector<AgentParams> placed;
  for (int tries = 0; static_cast<int>(placed.size()) < n && tries < 200 * n; ++tries) {
    AgentParams a;
    a.id = static_cast<int>(placed.size());
    const double kind = unit(rng);
    if (kind < 0.3) {
      a.radius = 0.2 + 0.6 * unit(rng);
    } else if (kind < 0.65) {
      a.shape = capsule(0.1 + 0.4 * unit(rng), 0.2 + 1.5 * unit(rng));
    } else {
      a.shape = box(0.2 + 1.5 * unit(rng), 0.2 + 1.0 * unit(rng));
    }
    a.shape.heading = 2 * kPi * unit(rng);
    a.sensing_range = 0.3 + 2.0 * unit(rng);
    completeAgent(a, GivenKeys{true, false});
    a.weight.delta = a.sensing_range;
    a.crf.kr = 5.0 * unit(rng);
    a.crf.kt = 5.0 * unit(rng);
    a.purpose.kg = 5.0 * unit(rng);
    a.purpose.max_speed = 0.1 + 20.0 * unit(rng);  // up to many ring widths per step: the cap must hold
    a.guard.gain = 50.0 * unit(rng);
    a.start = side * Vec3(2 * unit(rng) - 1, 2 * unit(rng) - 1, 0.0);
    a.goal = 3.0 * side * Vec3(2 * unit(rng) - 1, 2 * unit(rng) - 1, 0.0);
    const Outline mine = outlineAt(a, a.start);
    bool clear = true;
    double least = std::numeric_limits<double>::infinity();
    for (const Obstacle& o : s.obstacles) least = std::min(least, nearestPoints(mine, o).gap);
    for (const AgentParams& p : placed) least = std::min(least, nearestPoints(mine, outlineAt(p, p.start)).gap);
    clear = least > 0.0;
    if (!clear) continue;
    // Now and then slide it up against whatever is nearest, to within 1e-7 m.
    if (unit(rng) < 0.3 && least < 1.0) {
      for (const AgentParams& p : placed) {
        const NearestPoints np = nearestPoints(mine, outlineAt(p, p.start));
        if (np.gap == least) a.start += (np.gap - 1e-7) * np.normal;
      }
    }
    placed.push_back(a);
  }
  s.agents = placed;
  return s;
}

/// One Euler step of every agent through the filter never brings two true outlines, or an outline and an
/// obstacle, into overlap.
void expectNoShapedOverlapAfterOneStep(const Scenario& s, bool random_nominal, std::mt19937& rng) {
  WorldModel world(s);
  for (const AgentParams& a : s.agents) ASSERT_GE(world.addAgent(a), 0);
  world.step(testing::filteredVelocities(world, s, random_nominal, rng), s.run.dt);
  const auto& agents = world.agents();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Outline a = outlineAt(agents[i].params, agents[i].position);
    for (std::size_t j = i + 1; j < agents.size(); ++j)
      EXPECT_GE(nearestPoints(a, outlineAt(agents[j].params, agents[j].position)).gap, 0.0)
          << "agents " << i << " and " << j;
    for (std::size_t o = 0; o < s.obstacles.size(); ++o)
      EXPECT_GE(nearestPoints(a, s.obstacles[o]).gap, 0.0) << "agent " << i << " and obstacle " << o;
  }
  EXPECT_EQ(world.overlaps(), 0);
}

TEST(Shape, NoEulerStepMakesAnOverlapBetweenTrueShapes) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    const double dt = std::pow(10.0, -2.0 + 2.5 * std::uniform_real_distribution<double>(0, 1)(rng));
    const Scenario s = shapedCrowd(rng, 2 + trial % 30, dt);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expectNoShapedOverlapAfterOneStep(s, trial % 2 == 0, rng);
  }
}

/// Crowds of unicycles whose capsules, boxes and discs turn with them (a fifth of the agents single integrators),
/// one ring width for all (the braking guarantee needs every pair to sense each other), driven for many steps by
/// random desired velocities. Returns the steps at which two true outlines overlapped, or an outline entered an
/// obstacle, at the end of the step or at a quarter, half or three quarters of it, with the first in `first`.
/// `blind_to_turning`: each agent's filter takes its body for a disc that turning does not move.
int turningOverlapSteps(unsigned seed, bool blind_to_turning, std::string& first) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int overlapping = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double dt = std::pow(10.0, -2.0 + 1.4 * unit(rng));
    Scenario s = shapedCrowd(rng, 2 + trial % 25, dt);
    const double range = 0.3 + 2.0 * unit(rng);
    for (AgentParams& a : s.agents) {
      a.sensing_range = range;
      a.weight.delta = range;
      a.target_radius = a.radius + range;
      a.max_speed = 0.2 + 5.0 * unit(rng);
      if (unit(rng) < 0.2) continue;
      DynamicsParams& d = a.dynamics;
      d.kind = DynamicsKind::Unicycle;
      d.max_acceleration = 0.1 + 5.0 * unit(rng);
      d.max_turn_rate = 0.5 + 5.0 * unit(rng);
      d.max_angular_acceleration = unit(rng) < 0.2 ? kUnlimited : 1.0 + 20.0 * unit(rng);
      d.reverse = unit(rng) < 0.5;
      const double offset = unit(rng) < 0.5 ? 0.0 : 2 * kPi * unit(rng);  // the same outline as placed
      d.heading = a.shape.heading - offset;
      a.shape.heading = offset;
    }
    WorldModel world(s);
    for (const AgentParams& a : s.agents) EXPECT_GE(world.addAgent(a), 0);
    const auto& agents = world.agents();
    std::vector<Vec3> desired(agents.size(), Vec3::Zero()), command(agents.size());
    std::vector<Sensing> sensing;
    const auto overlapAt = [&](double part) {
      std::vector<Outline> outlines;
      for (std::size_t k = 0; k < agents.size(); ++k) {
        Vec3 at = agents[k].position;
        MotionState state = agents[k].motion;
        if (part > 0.0) advance(agents[k].params, command[k], part * dt, at, state);
        outlines.push_back(outlineAt(agents[k].params, at, state.heading));
      }
      for (std::size_t i = 0; i < outlines.size(); ++i) {
        for (std::size_t j = i + 1; j < outlines.size(); ++j)
          if (nearestPoints(outlines[i], outlines[j]).gap < -1e-12) return true;
        for (const Obstacle& o : s.obstacles)
          if (nearestPoints(outlines[i], o).gap < -1e-12) return true;
      }
      return false;
    };
    for (int step = 0; step < 60; ++step) {
      world.senseAll(sensing);
      for (std::size_t k = 0; k < agents.size(); ++k) {
        if (unit(rng) < 0.2) desired[k] = 10.0 * unit(rng) * testing::randomDirection(rng, 2);
        AgentParams p = agents[k].params;
        if (blind_to_turning) p.shape = ShapeParams{};
        command[k] = hasInertia(p) ? actuate(p, agents[k].motion, desired[k], sensing[k], dt)
                                   : safeVelocity(p, desired[k], sensing[k], dt);
        EXPECT_EQ(actuationFault(p, agents[k].motion, command[k], dt), "");
      }
      bool overlap = false;
      for (double part : {0.25, 0.5, 0.75, 1.0}) overlap = overlap || overlapAt(part);
      if (overlap && first.empty()) first = "trial " + std::to_string(trial) + ", step " + std::to_string(step);
      overlapping += overlap;
      world.step(command, dt);
    }
  }
  return overlapping;
}

TEST(Shape, NoStepOfTurningCapsulesAndBoxesMakesAnOverlap) {
  for (unsigned seed : {31u, 32u}) {
    std::string first;
    EXPECT_EQ(turningOverlapSteps(seed, false, first), 0) << "seed " << seed << ": " << first;
  }
}

TEST(Shape, BlindToTheirTurnCapsulesAndBoxesOverlap) {
  // The check above can fail: a filter that takes a turning capsule or box for a disc lets its ends swing into
  // what it senses.
  std::string first;
  EXPECT_GT(turningOverlapSteps(31, true, first), 0);
}

TEST(Shape, ForTwoDiscsTheNearestPointFormIsTheCentreForm) {
  // The controller along the nearest-point normal with the outlines' gap, fed two discs, gives today's command.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    AgentParams a;
    a.radius = 0.2 + unit(rng);
    a.sensing_range = a.weight.delta = 0.5 + 2 * unit(rng);
    a.goal = Vec3(10 * unit(rng) - 5, 10 * unit(rng) - 5, 0);
    a.safety = trial % 4 != 3;
    Sensing centre_form, normal_form;
    for (int k = 0; k < 1 + trial % 6; ++k) {
      const double r = 0.2 + unit(rng);
      const double distance = a.radius + r + (a.sensing_range + 0.2) * unit(rng) - 0.05;
      const double turn = 2 * kPi * unit(rng);
      NeighbourObservation n{distance * Vec3(std::cos(turn), std::sin(turn), 0), r};
      n.still = unit(rng) < 0.2;
      centre_form.neighbours.push_back(n);
      n.contact = static_cast<int>(normal_form.contacts.size());
      normal_form.contacts.push_back({distance - a.radius - r, n.offset / distance, n.offset * (1.0 - r / distance), r});
      normal_form.neighbours.push_back(n);
    }
    const Command c = computeCommand(a, Vec3::Zero(), centre_form, nullptr, 0.1);
    const Command d = computeCommand(a, Vec3::Zero(), normal_form, nullptr, 0.1);
    EXPECT_NEAR((c.u - d.u).norm(), 0.0, 1e-12) << trial;
    EXPECT_NEAR((c.ucr - d.ucr).norm(), 0.0, 1e-12) << trial;
    EXPECT_NEAR((c.uct - d.uct).norm(), 0.0, 1e-12) << trial;
    EXPECT_NEAR((c.us - d.us).norm(), 0.0, 1e-12) << trial;
  }
}

TEST(Shape, SensingGivesTheTrueShapesGapAndNormal) {
  // A long box lying across the line of centres: its end is nearer than its bounding disc says.
  AgentParams cart;
  cart.shape = box(3.0, 0.4);
  cart.shape.heading = kPi / 2;  // along y
  completeAgent(cart, GivenKeys{});
  const Body a{Vec3::Zero(), cart.radius, 2.0, 0.0, 0.0, &cart.shape, cart.shape.heading};
  const Body b{Vec3(1.0, 0, 0), 0.3, 2.0};
  ProximityAnswer candidates;
  GridProximity(0).query({a, b}, candidates);
  std::vector<Sensing> out;
  senseFromCandidates({a, b}, candidates, {}, out);
  ASSERT_EQ(out[0].neighbours.size(), 1u);
  const NeighbourObservation& n = out[0].neighbours[0];
  ASSERT_EQ(n.contact, 0);
  const OutlineContact& c = out[0].contacts[0];
  EXPECT_NEAR(c.gap, 1.0 - 0.2 - 0.3, 1e-12);
  EXPECT_NEAR((c.normal - Vec3::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c.nearest - Vec3(0.7, 0, 0)).norm(), 0.0, 1e-12);  // the disc's point nearest to the box
  EXPECT_DOUBLE_EQ(c.contact_radius, 0.3);
  ASSERT_EQ(out[1].neighbours.size(), 1u);
  ASSERT_EQ(out[1].contacts.size(), 1u);
  EXPECT_NEAR(out[1].contacts[0].gap, 0.5, 1e-12);
  EXPECT_NEAR((out[1].contacts[0].nearest - Vec3(-0.8, 0, 0)).norm(), 0.0, 1e-12);  // the box's face
  EXPECT_DOUBLE_EQ(out[1].contacts[0].contact_radius, 0.2);
}

}  // namespace
}  // namespace swirl
