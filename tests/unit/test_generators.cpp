// The scene generators and the checks of the paper's conditions (eq. 3 and condition 3 of eq. 23).
#include "swirl/generators.hpp"
#include "swirl/scenario.hpp"
#include "swirl/simulator.hpp"
#include "swirl/validation.hpp"

#include <gtest/gtest.h>

namespace swirl {
namespace {

GeneratorOptions options(const std::string& kind, int agents, unsigned seed = 1) {
  GeneratorOptions o;
  o.kind = kind;
  o.agents = agents;
  o.seed = seed;
  return o;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Generators, EveryKindLoadsCleanAndIsReproducible) {
  for (const std::string& kind : generatorKinds()) {
    const std::string text = generateScenario(options(kind, 6, 7));
    const Scenario s = parseScenario(text, kind + ".yaml");  // throws on anything the loader refuses
    EXPECT_EQ(s.agents.size(), 6u) << kind;
    EXPECT_TRUE(s.warnings.empty()) << kind << ": " << (s.warnings.empty() ? "" : s.warnings[0]);
    EXPECT_EQ(generateScenario(options(kind, 6, 7)), text) << kind << ": the same seed must give the same scene";
  }
}

TEST(Generators, TheSeedChangesTheRandomScenes) {
  for (const std::string kind : {"circle", "swaps", "crossing", "corridor", "maze", "rooms"})
    EXPECT_NE(generateScenario(options(kind, 6, 1)), generateScenario(options(kind, 6, 2))) << kind;
}

TEST(Generators, TheMazeIsAPerfectMazeThatTheAgentsSolve) {
  GeneratorOptions o = options("maze", 2, 3);
  o.cells = 3;
  const Scenario s = parseScenario(generateScenario(o), "maze.yaml");
  // A perfect maze of 3 x 3 cells has 12 inner walls, 8 of them opened (a spanning tree): 4 walls are left.
  EXPECT_EQ(s.obstacles.size(), 4u);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
  Simulator sim(s);
  sim.run(nullptr);
  for (const AgentRecord& a : sim.world().agents()) EXPECT_EQ(a.status, AgentStatus::Arrived) << a.params.id;
  EXPECT_EQ(sim.world().overlaps(), 0);
}

TEST(Generators, OpenScenesAreSolvedWithoutContact) {
  for (const std::string kind : {"circle", "swaps", "crossing", "lanes", "corridor"}) {
    const Scenario s = parseScenario(generateScenario(options(kind, 6, 5)), kind + ".yaml");
    Simulator sim(s);
    sim.run(nullptr);
    for (const AgentRecord& a : sim.world().agents())
      EXPECT_EQ(a.status, AgentStatus::Arrived) << kind << " agent " << a.params.id;
    EXPECT_EQ(sim.world().overlaps(), 0) << kind;
  }
}

TEST(Generators, BadOptionsNameTheOption) {
  EXPECT_THROW(generateScenario(options("spiral", 4)), GeneratorError);
  try {
    generateScenario(options("circle", 0));
    FAIL();
  } catch (const GeneratorError& e) {
    EXPECT_TRUE(contains(e.what(), "agents")) << e.what();
  }
  GeneratorOptions o = options("rooms", 400);
  o.cells = 2;
  EXPECT_NO_THROW(generateScenario(o));  // the rooms grow to hold everyone
}

TEST(Validation, NarrowPassagesAreFoundAndNamed) {
  // Two boxes leave a slot 1.6 wide; rho' = 0.6 for both agents, so eq. 23 needs 2 (0.6 + 0.6) = 2.4.
  const char* text = R"(name: slot
dimension: 2
workspace: {min: [-10, -10], max: [10, 10]}
agent_defaults: {radius: 0.3, delta: 0.3}
obstacles:
  - {type: box, min: [-1, -10], max: [1, -0.8]}
  - {type: box, min: [-1, 0.8], max: [1, 10]}
agents:
  - {id: 1, start: [-6, 0], goal: [6, 0]}
  - {id: 2, start: [6, 0], goal: [-6, 0]}
)";
  const Scenario s = parseScenario(text, "slot.yaml");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(contains(s.warnings[0], "slot.yaml: the passage at (")) << s.warnings[0];
  EXPECT_TRUE(contains(s.warnings[0], ") between obstacles[0] and obstacles[1] is 1.6 wide; 2.4 needed"))
      << s.warnings[0];
  EXPECT_TRUE(contains(s.warnings[0], "convergence guarantee does not hold")) << s.warnings[0];
  const auto passages = narrowPassages(s, neededPassageWidth(s));
  ASSERT_EQ(passages.size(), 1u);
  EXPECT_NEAR(passages[0].width, 1.6, 1e-9);
  EXPECT_LE(std::abs(passages[0].where.x()), 1.0);
  EXPECT_LE(std::abs(passages[0].where.y()), 2.4 / 16.0);  // within a grid spacing of the slot's middle

  // Wide enough: 2.6 > 2.4, no warning. The boxes touch the workspace sides, which is no passage either.
  std::string wide = text;
  wide.replace(wide.find("max: [1, -0.8]"), 14, "max: [1, -1.3]");
  wide.replace(wide.find("min: [-1, 0.8]"), 14, "min: [-1, 1.3]");
  EXPECT_TRUE(parseScenario(wide, "wide.yaml").warnings.empty());
}

TEST(Validation, GeneratedPassagesNarrowerThanEquation23AreWarnedAbout) {
  for (const std::string kind : {"corridor", "rooms", "maze", "lanes"}) {
    GeneratorOptions o = options(kind, 2, 1);
    o.passage_scale = 0.6;
    o.cells = 2;
    const Scenario s = parseScenario(generateScenario(o), kind + ".yaml");
    bool warned = false;
    for (const std::string& w : s.warnings) warned |= contains(w, "wide; 5.2 needed (eq. 23, condition 3");
    EXPECT_TRUE(warned) << kind;
  }
}

TEST(Generators, RobotsFaceTheirGoalsWithTheLimitsAsked) {
  GeneratorOptions o;
  o.kind = "crossing";
  o.agents = 6;
  o.model = "unicycle";
  o.max_acceleration = 1.5;
  o.max_turn_rate = 2.0;
  o.reverse = true;
  const Scenario s = parseScenario(generateScenario(o), "robots.yaml");
  for (const AgentParams& a : s.agents) {
    EXPECT_EQ(a.dynamics.kind, DynamicsKind::Unicycle);
    EXPECT_EQ(a.dynamics.max_acceleration, 1.5);
    EXPECT_EQ(a.dynamics.max_turn_rate, 2.0);
    EXPECT_EQ(a.dynamics.max_angular_acceleration, kUnlimited);
    EXPECT_TRUE(a.dynamics.reverse);
    const Vec3 toward = a.goal - a.start;
    EXPECT_NEAR(a.dynamics.heading, std::atan2(toward.y(), toward.x()), 1e-6);
  }
  o.model = "double_integrator";
  EXPECT_THROW(generateScenario(o), GeneratorError);  // a turn rate it does not have
  o.max_turn_rate = 0.0;
  o.reverse = false;
  EXPECT_EQ(parseScenario(generateScenario(o), "robots.yaml").agents[0].dynamics.kind, DynamicsKind::DoubleIntegrator);
  o.model = "tank";
  EXPECT_THROW(generateScenario(o), GeneratorError);
}

TEST(Validation, TheNeededWidthUsesTheTwoLargestExpandedRadii) {
  Scenario s;
  AgentParams a;
  a.radius = 1.0;
  a.sensing_range = 0.5;
  s.agents = {a, a, a};
  s.agents[1].radius = 2.0;  // rho' = 2.5
  EXPECT_DOUBLE_EQ(neededPassageWidth(s), 2.0 * (2.5 + 1.5));
}

}  // namespace
}  // namespace swirl
