// The wire adapter: round trips and the validation of every sample, without any transport.
#include "wire/adapter.hpp"
#include "wire/node.hpp"

#include <gtest/gtest.h>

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
