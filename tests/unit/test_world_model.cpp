// Ground truth: admission, arrival, the deadlock detector, failures and contact counting.
#include "swirl/simulator.hpp"
#include "swirl/world_model.hpp"

#include <gtest/gtest.h>

namespace swirl {
namespace {

Scenario emptyWorld() {
  Scenario s;
  s.name = "test";
  s.run.dt = 0.01;
  s.run.duration = 60;
  s.run.deadlock_window = 3.0;
  return s;
}

AgentParams agentAt(int id, Vec3 start, Vec3 goal) {
  AgentParams a;
  a.id = id;
  a.start = start;
  a.goal = goal;
  return a;
}

TEST(WorldModel, RejectsAnOverlappingStartAndADuplicateId) {
  WorldModel w(emptyWorld());
  EXPECT_EQ(w.addAgent(agentAt(1, Vec3(0, 0, 0), Vec3(5, 0, 0))), 0);
  std::string why;
  EXPECT_EQ(w.addAgent(agentAt(2, Vec3(1.5, 0, 0), Vec3(-5, 0, 0)), &why), -1);
  EXPECT_EQ(why, "start overlaps agent 1");
  EXPECT_EQ(w.addAgent(agentAt(1, Vec3(0, 5, 0), Vec3(-5, 5, 0)), &why), -1);
  EXPECT_EQ(why, "duplicate id 1");
  const auto events = w.takeEvents();
  ASSERT_EQ(events.size(), 3u);
  EXPECT_STREQ(toString(events[1].kind), "reject");
  EXPECT_EQ(w.agents()[1].status, AgentStatus::Rejected);
}

TEST(WorldModel, ArrivesWithinTheToleranceAndRecordsWhen) {
  WorldModel w(emptyWorld());
  w.addAgent(agentAt(1, Vec3(0, 0, 0), Vec3(0.5, 0, 0)));
  for (int k = 0; k < 44; ++k) w.step({Vec3(1, 0, 0)}, 0.01);
  EXPECT_EQ(w.agents()[0].status, AgentStatus::Active);  // at 0.44: 0.06 from the goal, outside the 0.05 zone
  w.step({Vec3(1, 0, 0)}, 0.01);                          // at 0.45: inside
  EXPECT_EQ(w.agents()[0].status, AgentStatus::Arrived);
  EXPECT_NEAR(w.agents()[0].arrival_time, 0.45, 1e-12);
  EXPECT_NEAR(w.agents()[0].path_length, 0.45, 1e-12);
  EXPECT_TRUE(w.settled());
}

TEST(WorldModel, AnAgentBlockedByAnObstacleIsDeadlockedAfterTheWindow) {
  Scenario s = emptyWorld();
  s.obstacles.push_back(Sphere{Vec3(0, 0, 0), 1.0});
  Simulator sim([&] {
    s.agents.push_back(agentAt(1, Vec3(-5, 0, 0), Vec3(5, 0, 0)));
    s.agents[0].guard = GuardParams{30.0, 0.3};
    return s;
  }());
  sim.run(nullptr);
  const AgentRecord& a = sim.world().agents()[0];
  EXPECT_EQ(a.status, AgentStatus::Deadlocked);
  EXPECT_LT(sim.world().time(), 20.0);  // detected, not run to the 60 s time-out
  EXPECT_GE(sim.world().minObstacleClearance(), -0.1);
  bool said = false;
  for (const Event& e : sim.world().takeEvents()) said |= e.kind == EventKind::Deadlock;
  EXPECT_TRUE(said);
}

TEST(WorldModel, AFrozenFailedBodyStaysAnObstacleAndNeverMoves) {
  WorldModel w(emptyWorld());
  w.addAgent(agentAt(1, Vec3(0, 0, 0), Vec3(5, 0, 0)));
  w.addAgent(agentAt(2, Vec3(0, 5, 0), Vec3(5, 5, 0)));
  w.markFailed(0, true, "lost");
  w.step({Vec3(1, 0, 0), Vec3(1, 0, 0)}, 0.1);
  EXPECT_EQ(w.agents()[0].position, Vec3(0, 0, 0));
  EXPECT_TRUE(w.agents()[0].present());
  std::vector<Sensing> sensing;
  std::vector<Body> bodies;
  std::vector<int> slots;
  w.bodies(bodies, slots);
  EXPECT_EQ(bodies.size(), 2u);
  w.markFailed(1, false, "removed");
  w.bodies(bodies, slots);
  EXPECT_EQ(bodies.size(), 1u);
}

TEST(WorldModel, CountsOverlapsAndTheSmallestSeparation) {
  WorldModel w(emptyWorld());
  w.addAgent(agentAt(1, Vec3(0, 0, 0), Vec3(-5, 0, 0)));
  w.addAgent(agentAt(2, Vec3(2.5, 0, 0), Vec3(5, 0, 0)));
  EXPECT_NEAR(w.minSeparation(), 0.5, 1e-12);
  w.takeEvents();
  w.step({Vec3(1, 0, 0), Vec3(0, 0, 0)}, 1.0);  // now 1.5 apart: 0.5 overlap
  EXPECT_NEAR(w.minSeparation(), -0.5, 1e-12);
  EXPECT_EQ(w.overlaps(), 1);
  w.step({Vec3(0, 0, 0), Vec3(0, 0, 0)}, 1.0);  // still in contact: counted again, logged once
  EXPECT_EQ(w.overlaps(), 2);
  const auto events = w.takeEvents();
  ASSERT_EQ(events.size(), 2u);  // one for each agent of the pair
  EXPECT_STREQ(toString(events[0].kind), "contact");
  EXPECT_EQ(events[0].detail, "agent 2, overlap 0.500000 m");
}

}  // namespace
}  // namespace swirl

namespace swirl {
namespace {

TEST(WorldModel, AStallBesideADeadBodyNamesThePassageAndItsWidths) {
  Scenario s = emptyWorld();
  s.obstacles.push_back(HalfSpace{Vec3(0, 1.5, 0), Vec3(0, -1, 0)});  // a wall above: free space below y = 1.5
  WorldModel w(s);
  w.addAgent(agentAt(1, Vec3(0, 0, 0), Vec3(0, -5, 0)));
  w.addAgent(agentAt(2, Vec3(-2.5, 0, 0), Vec3(8, 0, 0)));
  w.markFailed(0, true, "killed");
  std::string stall;
  for (int k = 0; k < 400 && stall.empty(); ++k) {
    w.step({Vec3::Zero(), Vec3::Zero()}, s.run.dt);  // agent 2 holds still: it stalls
    for (const Event& e : w.takeEvents())
      if (e.kind == EventKind::Stall) stall = e.detail;
  }
  EXPECT_NE(stall.find("beside the dead body of agent 1 at (0.00, 0.00, 0.00)"), std::string::npos) << stall;
  EXPECT_NE(stall.find("0.50 m to obstacles[0]"), std::string::npos) << stall;
  EXPECT_NE(stall.find("it needs 2.00 m"), std::string::npos) << stall;
}

}  // namespace
}  // namespace swirl
