// An agent from flags: what swirl_agent's flags give over a scenario, and the error each bad flag gets.
#include "swirl/agent_flags.hpp"

#include <gtest/gtest.h>

#include <string>

namespace swirl {
namespace {

const char* kScene = R"(name: flags
dimension: 2
workspace: {min: [-10, -10], max: [10, 10]}
agent_defaults: {radius: 0.5, delta: 1.5}
agents:
  - {id: 1, start: [-4, 0], goal: [4, 0]}
  - {id: 2, start: [4, 0], goal: [-4, 0], radius: 0.8}
  - {id: 5, start: [0, 4], goal: [0, -4]}
)";

AgentFlags withScenario() {
  AgentFlags f;
  f.has_scenario = true;
  return f;
}

FlagError errorOf(const AgentFlags& flags, const Scenario& scenario) {
  try {
    agentsFromFlags(flags, scenario);
  } catch (const FlagError& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return FlagError("", "");
}

TEST(AgentFlags, AListedIdIsTheScenariosAgent) {
  const Scenario s = parseScenario(kScene, "flags.yaml");
  AgentFlags f = withScenario();
  f.id = 2;
  const auto agents = agentsFromFlags(f, s);
  ASSERT_EQ(agents.size(), 1u);
  EXPECT_EQ(agents[0].id, 2);
  EXPECT_DOUBLE_EQ(agents[0].radius, 0.8);
  EXPECT_DOUBLE_EQ(agents[0].start.x(), 4.0);
}

TEST(AgentFlags, AnUnlistedIdNeedsStartAndGoal) {
  const Scenario s = parseScenario(kScene, "flags.yaml");
  AgentFlags f = withScenario();
  f.id = 9;
  EXPECT_EQ(errorOf(f, s).flag(), "--start/--goal");
  f.start = "1,2";
  f.goal = "3,-4";
  const AgentParams a = agentsFromFlags(f, s).at(0);
  EXPECT_EQ(a.id, 9);
  EXPECT_DOUBLE_EQ(a.radius, 0.5);  // the scenario's defaults
  EXPECT_DOUBLE_EQ(a.goal.y(), -4.0);
  EXPECT_DOUBLE_EQ(a.target_radius, 0.5 + 1.5);  // completed: rho + the ring
}

TEST(AgentFlags, OverridesApplyToEveryHostedAgent) {
  const Scenario s = parseScenario(kScene, "flags.yaml");
  AgentFlags f = withScenario();
  f.ids = "1-2,5";
  f.delta = 2.0;
  f.kt = 0.0;
  f.velocity = "1,0";
  const auto agents = agentsFromFlags(f, s);
  ASSERT_EQ(agents.size(), 3u);
  for (const AgentParams& a : agents) {
    EXPECT_DOUBLE_EQ(a.weight.delta, 2.0);
    EXPECT_DOUBLE_EQ(a.sensing_range, 2.0);  // the ring follows delta unless given
    EXPECT_DOUBLE_EQ(a.weight.cutoff, 2.0);
    EXPECT_DOUBLE_EQ(a.crf.kt, 0.0);
    EXPECT_EQ(a.purpose.kind, PurposeKind::Constant);
  }
  EXPECT_EQ(agents[2].id, 5);
}

TEST(AgentFlags, TheSensingRangeWinsOverDelta) {
  const Scenario s = parseScenario(kScene, "flags.yaml");
  AgentFlags f = withScenario();
  f.id = 1;
  f.delta = 2.0;
  f.sensing_range = 3.0;
  EXPECT_DOUBLE_EQ(agentsFromFlags(f, s).at(0).sensing_range, 3.0);
}

TEST(AgentFlags, ACapsuleTakesNoRadiusFlag) {
  const Scenario s = parseScenario(
      "agent_defaults: {shape: {type: capsule, radius: 0.3, length: 1}}\n"
      "agents:\n  - {id: 1, start: [-4, 0], goal: [4, 0]}\n",
      "carts.yaml");
  AgentFlags f = withScenario();
  f.id = 1;
  f.radius = 0.5;
  const FlagError e = errorOf(f, s);
  EXPECT_EQ(e.flag(), "--radius");
  EXPECT_NE(std::string(e.what()).find("capsule or a box"), std::string::npos) << e.what();
  f.radius.reset();
  EXPECT_DOUBLE_EQ(agentsFromFlags(f, s).at(0).radius, 0.8);  // its bounding radius
}

TEST(AgentFlags, BadFlagsNameTheFlagAndTheValue) {
  const Scenario s = parseScenario(kScene, "flags.yaml");
  AgentFlags f = withScenario();
  f.ids = "1-3";
  FlagError e = errorOf(f, s);
  EXPECT_EQ(e.flag(), "--ids");
  EXPECT_NE(std::string(e.what()).find("agent 3"), std::string::npos) << e.what();
  f.ids = "1,2";
  f.one_agent_flags = {"--start"};
  EXPECT_NE(std::string(errorOf(f, s).what()).find("--start"), std::string::npos);
  f = withScenario();
  f.id = 1;
  f.velocity = "0,0";
  EXPECT_EQ(errorOf(f, s).flag(), "--velocity");
  f.velocity = "1,x";
  EXPECT_NE(std::string(errorOf(f, s).what()).find("'1,x'"), std::string::npos);
  f = AgentFlags{};
  f.ids = "1";
  EXPECT_NE(std::string(errorOf(f, s).what()).find("needs --scenario"), std::string::npos);
  f = AgentFlags{};
  EXPECT_EQ(errorOf(f, s).flag(), "--id");
}

TEST(AgentFlags, IdLists) {
  EXPECT_EQ(parseIdList("0-3,7"), (std::vector<int>{0, 1, 2, 3, 7}));
  EXPECT_EQ(parseIdList("9,2"), (std::vector<int>{2, 9}));
  for (const char* bad : {"2-1", "1,x", "1,1", "", "-3"}) EXPECT_THROW(parseIdList(bad), FlagError) << bad;
}

TEST(AgentFlags, Vectors) {
  EXPECT_EQ(parseVectorFlag("--start", "1,2,3", 3), Vec3(1, 2, 3));
  EXPECT_EQ(parseVectorFlag("--start", "1,2", 2), Vec3(1, 2, 0));
  for (const char* bad : {"1", "1,2,3", "1,nan", "a,b", "1,2x"}) EXPECT_THROW(parseVectorFlag("--start", bad, 2), FlagError) << bad;
}

}  // namespace
}  // namespace swirl
