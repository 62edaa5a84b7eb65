// The wire adapter: round trips and the validation of every sample, without any transport.
#include "wire/adapter.hpp"
#include "wire/node.hpp"

#include "swirl/shape.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace swirl::wire {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidSample& e) {
    return e.what();
  }
  return "";
}

TEST(Adapter, CommandRoundTripIsExact) {
  Command c;
  c.u = Vec3(0.1, -2.0 / 3.0, 1e-300);
  c.ug = Vec3(1, 2, 3);
  c.uct = Vec3(-1e-17, 0, 5);
  const CommandIn in = fromMessage(toMessage(4, 99, 12, c, swirl::wire::CommandKind::Move));
  EXPECT_EQ(in.id, 4);
  EXPECT_EQ(in.incarnation, 99u);
  EXPECT_EQ(in.step, 12u);
  EXPECT_FALSE(in.leaving);
  EXPECT_EQ(in.command.u, c.u);
  EXPECT_EQ(in.command.ug, c.ug);
  EXPECT_EQ(in.command.uct, c.uct);
}

TEST(Adapter, SensingRoundTripIsExact) {
  Sensing s;
  s.neighbours.push_back({Vec3(1.5, -0.25, 0), 0.8});
  s.boundary.push_back({Vec3(0, 1.2, 0), Vec3(0, -1, 0)});
  const SensingIn in = fromMessage(toMessage(2, 7, 0.07, Vec3(3, 4, 0), s));
  EXPECT_EQ(in.position, Vec3(3, 4, 0));
  ASSERT_EQ(in.sensing.neighbours.size(), 1u);
  EXPECT_EQ(in.sensing.neighbours[0].offset, s.neighbours[0].offset);
  EXPECT_EQ(in.sensing.neighbours[0].radius, 0.8);
  ASSERT_EQ(in.sensing.boundary.size(), 1u);
  EXPECT_EQ(in.sensing.boundary[0].normal, Vec3(0, -1, 0));
}

TEST(Adapter, AnnouncementCarriesTheFinishKind) {
  AgentParams p;
  p.id = 5;
  p.purpose.kind = PurposeKind::Constant;
  p.purpose.velocity = Vec3(-2, 0, 0);
  const Announced a = fromMessage(toMessage(p, 3));
  EXPECT_EQ(a.params.purpose.kind, PurposeKind::Constant);
  EXPECT_EQ(a.params.purpose.velocity, Vec3(-1, 0, 0));
  p.purpose.kind = PurposeKind::Attractor;
  EXPECT_EQ(fromMessage(toMessage(p, 3)).params.purpose.kind, PurposeKind::Attractor);
}

TEST(Adapter, RefusesNonFiniteAndAbsurdCommands) {
  Command c;
  c.u = Vec3(kNan, 0, 0);
  EXPECT_EQ(refusal([&] { fromMessage(toMessage(1, 0, 0, c, swirl::wire::CommandKind::Move)); }), "CommandSample.u.x: not finite (got nan)");
  c.u = Vec3(0, -kInf, 0);
  EXPECT_EQ(refusal([&] { fromMessage(toMessage(1, 0, 0, c, swirl::wire::CommandKind::Move)); }), "CommandSample.u.y: not finite (got -inf)");
  c.u = Vec3(0, 0, 1e9);
  EXPECT_EQ(refusal([&] { fromMessage(toMessage(1, 0, 0, c, swirl::wire::CommandKind::Move)); }), "CommandSample.u.z: beyond 1000 (got 1000000000)");
  c.u = Vec3::Zero();
  c.uo = Vec3(kNan, 0, 0);
  EXPECT_NE(refusal([&] { fromMessage(toMessage(1, 0, 0, c, swirl::wire::CommandKind::Move)); }), "");
  EXPECT_NE(refusal([&] { fromMessage(toMessage(-3, 0, 0, Command{}, swirl::wire::CommandKind::Move)); }), "");
}

TEST(Adapter, RefusesBrokenSensingAndAnnouncements) {
  Sensing s;
  s.boundary.push_back({Vec3(0, 1, 0), Vec3(0, -2, 0)});  // not a unit normal
  EXPECT_NE(refusal([&] { fromMessage(toMessage(1, 0, 0.0, Vec3::Zero(), s)); }).find("not a unit vector"),
            std::string::npos);
  s.boundary.clear();
  s.neighbours.push_back({Vec3(1, 0, 0), -1.0});
  EXPECT_NE(refusal([&] { fromMessage(toMessage(1, 0, 0.0, Vec3::Zero(), s)); }).find("neighbours[0].radius"),
            std::string::npos);
  AgentParams p;
  p.radius = kNan;
  EXPECT_EQ(refusal([&] { fromMessage(toMessage(p, 1)); }), "Announcement.radius: not finite (got nan)");
  p.radius = 1.0;
  p.start = Vec3(1e7, 0, 0);
  EXPECT_NE(refusal([&] { fromMessage(toMessage(p, 1)); }).find("Announcement.start.x"), std::string::npos);
}

TEST(Adapter, KeepsTheNearestWhenTooManyAreSeen) {
  Sensing s;
  for (int k = 0; k < 300; ++k) s.neighbours.push_back({Vec3(300.0 - k, 0, 0), 1.0});
  const SensingIn in = fromMessage(toMessage(1, 0, 0.0, Vec3::Zero(), s));
  ASSERT_EQ(in.sensing.neighbours.size(), kMaxObservations);
  EXPECT_EQ(in.sensing.neighbours[0].offset.x(), 1.0);
}

TEST(Adapter, RobotSamplesCarryTheMotionAndTheStoppingPathsExactly) {
  Sensing s;
  for (int k = 0; k < 300; ++k) s.neighbours.push_back({Vec3(300.0 - k, 0, 0), 1.0, 1, false, 0.001 * (300 - k)});
  MotionState motion;
  motion.velocity = Vec3(0.3, -1.0 / 3.0, 0);
  motion.speed = -0.25;
  motion.heading = -3.0;
  motion.turn_rate = 1e-300;
  const SensingIn in = fromMessage(toRobotMessage(6, 40, 2.0, Vec3(1, 2, 0), motion, s));
  EXPECT_EQ(in.id, 6);
  EXPECT_EQ(in.step, 40u);
  EXPECT_EQ(in.motion.velocity, motion.velocity);
  EXPECT_EQ(in.motion.speed, motion.speed);
  EXPECT_EQ(in.motion.heading, motion.heading);
  EXPECT_EQ(in.motion.turn_rate, motion.turn_rate);
  // The nearest kMaxObservations are kept, each with its own stopping path.
  ASSERT_EQ(in.sensing.neighbours.size(), kMaxObservations);
  for (const NeighbourObservation& n : in.sensing.neighbours) EXPECT_EQ(n.stopping_distance, 0.001 * n.offset.x());

  Command c;
  c.u = Vec3(1, 0, 0);
  c.actuation = Vec3(0.5, -0.75, 0);
  const CommandIn out = fromMessage(toRobotMessage(6, 9, 40, c, CommandKind::Move));
  EXPECT_EQ(out.command.u, c.u);
  EXPECT_EQ(out.command.actuation, c.actuation);
  EXPECT_EQ(out.incarnation, 9u);
  // A single integrator's actuation is its velocity.
  EXPECT_EQ(fromMessage(toMessage(6, 9, 40, c, CommandKind::Move)).command.actuation, c.u);
}

/// Two neighbours, the first a shaped pair, and one boundary point seen by a shaped body.
Sensing shapedSensing() {
  Sensing s;
  s.neighbours.push_back({Vec3(2, 0, 0), 1.0});
  s.neighbours.back().contact = 0;
  s.contacts.push_back({0.25, Vec3(0.6, 0.8, 0), Vec3(1.5, 0.1, 0), 0.3});
  s.neighbours.push_back({Vec3(0, 3, 0), 0.5});
  s.boundary.push_back({Vec3(0, -1, 0), Vec3::UnitY()});
  s.boundary.back().shaped = true;
  s.boundary.back().gap = 1.0 / 3.0;
  return s;
}

TEST(Adapter, ShapedSensingCarriesTheNearestPointsExactly) {
  const Sensing s = shapedSensing();
  const SensingIn in = fromMessage(toRobotMessage(6, 40, 2.0, Vec3(1, 2, 0), MotionState{}, s));
  ASSERT_EQ(in.sensing.neighbours.size(), 2u);
  ASSERT_EQ(in.sensing.neighbours[0].contact, 0);
  ASSERT_EQ(in.sensing.contacts.size(), 1u);
  const OutlineContact& c = in.sensing.contacts[0];
  EXPECT_EQ(c.gap, 0.25);
  EXPECT_EQ(c.normal, Vec3(0.6, 0.8, 0));
  EXPECT_EQ(c.nearest, Vec3(1.5, 0.1, 0));
  EXPECT_EQ(c.contact_radius, 0.3);
  EXPECT_EQ(in.sensing.neighbours[1].contact, -1);  // two discs: the centre form
  ASSERT_EQ(in.sensing.boundary.size(), 1u);
  EXPECT_TRUE(in.sensing.boundary[0].shaped);
  EXPECT_EQ(in.sensing.boundary[0].gap, 1.0 / 3.0);
  // Discs only: nothing more goes on the wire.
  Sensing discs;
  discs.neighbours.push_back({Vec3(2, 0, 0), 1.0});
  const msg::RobotSensingSample m = toRobotMessage(6, 40, 2.0, Vec3(1, 2, 0), MotionState{}, discs);
  EXPECT_TRUE(m.contacts().empty());
  EXPECT_TRUE(m.boundary_gap().empty());
}

TEST(Adapter, RefusesBrokenShapeContacts) {
  const Sensing s = shapedSensing();
  msg::RobotSensingSample m = toRobotMessage(1, 0, 0.0, Vec3::Zero(), MotionState{}, s);
  m.contacts()[0].gap(kNan);
  EXPECT_EQ(refusal([&] { fromMessage(m); }), "RobotSensingSample.contacts[0].gap: not finite (got nan)");
  m = toRobotMessage(1, 0, 0.0, Vec3::Zero(), MotionState{}, s);
  m.contacts()[0].normal().x(3.0);
  EXPECT_NE(refusal([&] { fromMessage(m); }).find("RobotSensingSample.contacts[0].normal"), std::string::npos);
  m = toRobotMessage(1, 0, 0.0, Vec3::Zero(), MotionState{}, s);
  m.contacts()[0].nearest().y(kInf);
  EXPECT_EQ(refusal([&] { fromMessage(m); }), "RobotSensingSample.contacts[0].nearest.y: not finite (got inf)");
  m = toRobotMessage(1, 0, 0.0, Vec3::Zero(), MotionState{}, s);
  m.contacts()[0].contact_radius(-1.0);
  EXPECT_EQ(refusal([&] { fromMessage(m); }),
            "RobotSensingSample.contacts[0].contact_radius: must be in (0, 1000] (got -1)");
  m = toRobotMessage(1, 0, 0.0, Vec3::Zero(), MotionState{}, s);
  m.contacts().pop_back();
  EXPECT_NE(refusal([&] { fromMessage(m); }).find("must be empty or have one per neighbour (2)"), std::string::npos);
  m = toRobotMessage(1, 0, 0.0, Vec3::Zero(), MotionState{}, s);
  m.boundary_gap()[0] = 1e9;
  EXPECT_EQ(refusal([&] { fromMessage(m); }), "RobotSensingSample.boundary_gap[0]: beyond 1000 (got 1000000000)");
  m.boundary_gap().push_back(0.0);
  EXPECT_NE(refusal([&] { fromMessage(m); }).find("one per boundary point (1)"), std::string::npos);
}

TEST(Adapter, RefusesBrokenRobotSamples) {
  Sensing s;
  s.neighbours.push_back({Vec3(2, 0, 0), 1.0, 1, false, kNan});
  EXPECT_EQ(refusal([&] { fromMessage(toRobotMessage(1, 0, 0.0, Vec3::Zero(), MotionState{}, s)); }),
            "RobotSensingSample.stopping_distance[0]: must be in [0, 1000] (got nan)");
  s.neighbours[0].stopping_distance = 0.5;
  msg::RobotSensingSample m = toRobotMessage(1, 0, 0.0, Vec3::Zero(), MotionState{}, s);
  m.stopping_distance().clear();
  EXPECT_NE(refusal([&] { fromMessage(m); }).find("one per neighbour"), std::string::npos);
  MotionState motion;
  motion.heading = 4.0;
  EXPECT_EQ(refusal([&] { fromMessage(toRobotMessage(1, 0, 0.0, Vec3::Zero(), motion, s)); }),
            "RobotSensingSample.motion.heading: beyond 3.1415926535897931 (got 4)");
  m = toRobotMessage(1, 0, 0.0, Vec3(kInf, 0, 0), MotionState{}, s);
  EXPECT_EQ(refusal([&] { fromMessage(m); }), "RobotSensingSample.sensing.position.x: not finite (got inf)");
  m = toRobotMessage(1, 0, 0.0, Vec3::Zero(), MotionState{}, s);
  m.agent_id(2);
  EXPECT_NE(refusal([&] { fromMessage(m); }).find("differs from sensing.agent_id 1"), std::string::npos);

  Command c;
  c.actuation = Vec3(0, kNan, 0);
  EXPECT_EQ(refusal([&] { fromMessage(toRobotMessage(1, 0, 0, c, CommandKind::Move)); }),
            "RobotCommandSample.actuation.y: not finite (got nan)");
  c.actuation = Vec3::Zero();
  c.us = Vec3(1e9, 0, 0);
  EXPECT_EQ(refusal([&] { fromMessage(toRobotMessage(1, 0, 0, c, CommandKind::Move)); }),
            "RobotCommandSample.command.us.x: beyond 1000 (got 1000000000)");
}

TEST(Adapter, MarkersDrawACapsuleAsItIsAndADiscAsADisc) {
  ShapeParams capsule;
  capsule.kind = ShapeKind::Capsule;
  capsule.radius = 0.3;
  capsule.length = 1.0;
  const Outline truth = outlineOf(capsule, 0.8, Vec3(2, 1, 0), 0.7);  // turned by 0.7 rad
  MirroredBody cart, disc;
  cart.id = 1;
  cart.position = Vec3(2, 1, 0);
  cart.radius = 0.8;
  cart.outline = outlinePoints(truth);
  disc.id = 2;
  disc.radius = 0.5;
  const ros2::MarkerArray m = toMarkerArray(0.0, 2, Vec3(-5, -5, 0), Vec3(5, 5, 0), {}, {cart, disc});
  int seen = 0;
  for (const auto& marker : m.markers()) {
    if (marker.ns() != "agents") continue;
    ++seen;
    if (marker.id() == 2) {
      EXPECT_EQ(marker.type(), 3);  // CYLINDER, 2 rho across
      EXPECT_DOUBLE_EQ(marker.scale().x(), 1.0);
      continue;
    }
    EXPECT_EQ(marker.type(), 11);  // TRIANGLE_LIST: a fan from the centre over the outline
    ASSERT_EQ(marker.points().size(), 3 * cart.outline.size());
    double worst = 0.0, farthest = 0.0;
    for (std::size_t k = 0; k < marker.points().size(); ++k) {
      const auto& p = marker.points()[k];
      const Vec3 at(p.x(), p.y(), p.z());
      if (k % 3 == 0) {
        EXPECT_EQ(at, cart.position);
        continue;
      }
      Outline point;  // a point on the true outline is at gap 0 from it
      point.core[0] = at;
      worst = std::max(worst, std::abs(nearestPoints(point, truth).gap));
      farthest = std::max(farthest, (at - cart.position).norm());
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_NEAR(farthest, 0.8, 1e-9);  // the caps' far ends, 0.5 + 0.3 m out along the heading
  }
  EXPECT_EQ(seen, 2);
}

TEST(HandshakeRetry, EveryTenSecondsThreeTimesThenLonger) {
  using std::chrono::seconds;
  HandshakeRetry retry;
  HandshakeRetry::Clock::time_point t{};
  retry.made(t);
  std::vector<long> waits;  // the wait before each new participant [s]
  for (int k = 0; k < 6; ++k) {
    long waited = 0;
    while (!retry.due(t + seconds(waited))) ++waited;
    waits.push_back(waited);
    t += seconds(waited);
    retry.failed();
    retry.made(t);
  }
  EXPECT_EQ(waits, (std::vector<long>{10, 10, 10, 20, 40, 60}));
  EXPECT_DOUBLE_EQ(retry.waited(t + seconds(7)), 7.0);
}

}  // namespace
}  // namespace swirl::wire
