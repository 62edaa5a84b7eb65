// The scenario loader: what a good file gives, and the error every bad input gets (file, line, field, value).
#include "swirl/scenario.hpp"

#include <gtest/gtest.h>

#include <string>

namespace swirl {
namespace {

// The disc keeps 10 m from every side: condition 3 of eq. 23 holds (2 (2.5 + 2.5) = 10 m).
const char* kGood = R"(name: ok
dimension: 2
workspace: {min: [-12, -10], max: [12, 20]}
run: {dt: 0.01, duration: 20, integrator: rk4}
agent_defaults:
  radius: 1
  delta: 1.5
obstacles:
  - {type: circle, center: [0, 6], radius: 1}
agents:
  - {id: 1, start: [-4, 0], goal: [4, 0]}
  - {id: 2, start: [4, 0], goal: [-4, 0]}
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

ScenarioError errorOf(const std::string& text) {
  try {
    parseScenario(text, "bad.yaml");
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ScenarioError("", 0, "", "", "");
}

TEST(Scenario, GoodFileGivesTheModel) {
  const Scenario s = parseScenario(kGood, "ok.yaml");
  EXPECT_EQ(s.dimension, 2);
  ASSERT_EQ(s.agents.size(), 2u);
  EXPECT_EQ(s.agents[1].start, Vec3(4, 0, 0));
  EXPECT_EQ(s.run.integrator, Integrator::RK4);
  EXPECT_DOUBLE_EQ(s.agents[0].sensing_range, 1.5);   // defaults to delta
  EXPECT_DOUBLE_EQ(s.agents[0].target_radius, 2.5);   // rho + sensing range, the smallest eq. 3 allows
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<Sphere>(s.obstacles[0]));
}

TEST(Scenario, UnknownKeyNamesTheKeyAndItsLine) {
  const ScenarioError e = errorOf(replace(kGood, "  delta: 1.5\n", "  delta: 1.5\n  dleta: 2\n"));
  EXPECT_EQ(e.line(), 8);
  EXPECT_EQ(e.field(), "agent_defaults.dleta");
  EXPECT_EQ(e.value(), "'dleta'");
  EXPECT_NE(std::string(e.what()).find("bad.yaml:8"), std::string::npos) << e.what();
}

TEST(Scenario, WrongTypeNamesFieldAndValue) {
  const ScenarioError e = errorOf(replace(kGood, "dt: 0.01", "dt: fast"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.field(), "run.dt");
  EXPECT_EQ(e.value(), "'fast'");
}

TEST(Scenario, NegativeRadius) {
  const ScenarioError e = errorOf(replace(kGood, "{id: 2, start", "{id: 2, radius: -1, start"));
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.field(), "agents[1].radius");
  EXPECT_EQ(e.value(), "'-1'");
}

TEST(Scenario, DeltaMustBePositive) {
  for (const char* bad : {"0", "-0.5"}) {
    const ScenarioError e = errorOf(replace(kGood, "  delta: 1.5", std::string("  delta: ") + bad));
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.field(), "agent_defaults.delta");
    EXPECT_EQ(e.value(), "'" + std::string(bad) + "'");
  }
}

TEST(Scenario, GoalInsideAnObstacle) {
  const ScenarioError e = errorOf(replace(kGood, "goal: [-4, 0]", "goal: [0, 6]"));
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.field(), "agents[1].goal");
  EXPECT_EQ(e.value(), "[0, 6]");
  EXPECT_NE(std::string(e.what()).find("obstacles[0]"), std::string::npos) << e.what();
}

TEST(Scenario, OverlappingStarts) {
  const ScenarioError e = errorOf(replace(kGood, "start: [4, 0]", "start: [-2.5, 0]"));
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.field(), "agents[1].start");
  EXPECT_EQ(e.value(), "[-2.5, 0]");
}

TEST(Scenario, OverlappingTargetZonesAreWarnedAbout) {
  // Goals 4 apart with T_i of radius 2.5 each: eq. 3 fails, so the guarantee does not hold, but the scene can run.
  const Scenario s = parseScenario(replace(kGood, "goal: [-4, 0]", "goal: [8, 0]"), "zones.yaml");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("zones.yaml:12: agents[1].goal: [8, 0]"), std::string::npos) << s.warnings[0];
  EXPECT_NE(s.warnings[0].find("meets agent 1's by 1"), std::string::npos) << s.warnings[0];
  EXPECT_NE(s.warnings[0].find("convergence guarantee does not hold"), std::string::npos) << s.warnings[0];
}

TEST(Scenario, TargetZoneMeetingAnObstacleIsWarnedAbout) {
  // The goal 1.5 from the disc's edge, with T_i of radius 2.5.
  const Scenario s = parseScenario(replace(kGood, "goal: [-4, 0]", "goal: [0, 3.5]"), "zones.yaml");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("agents[1].goal: [0, 3.5]: the target zone T_i (radius 2.5) meets obstacles[0]"),
            std::string::npos)
      << s.warnings[0];
}

TEST(Scenario, AKeyThatIsNotANameIsAnErrorNotACrash) {
  // Found by tests/fuzz/fuzz_scenario.cpp: a YAML anchor turns a key into a non-scalar, and yaml-cpp's conversion
  // exception escaped the loader.
  const ScenarioError e = errorOf(replace(kGood, "{id: 2, start:", "{id: 2, &start:"));
  EXPECT_EQ(e.line(), 12);  // the agent's line (the file's first line is line 1)
  EXPECT_EQ(e.field(), "agents[1]");
  const ScenarioError f = errorOf(replace(kGood, "name: ok", "{[1, 2]: 3}: ok"));
  EXPECT_EQ(f.line(), 1);
}

TEST(Scenario, MoreBadInputs) {
  EXPECT_EQ(errorOf(replace(kGood, "{id: 2,", "{id: 1,")).field(), "agents[1].id");              // duplicate
  EXPECT_EQ(errorOf(replace(kGood, "goal: [4, 0]", "goal: [4, 0, 1]")).field(), "agents[0].goal");  // wrong size
  EXPECT_EQ(errorOf(replace(kGood, "dimension: 2", "dimension: 4")).field(), "dimension");
  EXPECT_EQ(errorOf(replace(kGood, "rk4", "leapfrog")).field(), "run.integrator");
  EXPECT_EQ(errorOf(replace(kGood, "type: circle", "type: torus")).field(), "obstacles[0].type");
  EXPECT_EQ(errorOf(replace(kGood, "start: [-4, 0]", "start: [-14, 0]")).field(), "agents[0].start");
  EXPECT_EQ(errorOf(replace(kGood, "{id: 2, start: [4, 0], goal: [-4, 0]}", "{id: 2, goal: [-4, 0]}")).field(),
            "agents[1].start");
  EXPECT_EQ(errorOf(replace(kGood, "  delta: 1.5", "  delta: .nan")).field(), "agent_defaults.delta");
  EXPECT_EQ(errorOf("agents: [").field(), "(file)");
  const ScenarioError solver =
      errorOf(replace(kGood, "  delta: 1.5", "  delta: 1.5\n  prf: {kind: harmonic, solver: fastest}"));
  EXPECT_EQ(solver.field(), "agent_defaults.prf.solver");
  EXPECT_EQ(solver.value(), "'fastest'");
}

TEST(Scenario, TheHarmonicSolverIsChosenPerAgent) {
  const Scenario s = parseScenario(
      replace(kGood, "  delta: 1.5", "  delta: 1.5\n  prf: {kind: harmonic, solver: multigrid}"), "good.yaml");
  EXPECT_EQ(s.agents[0].purpose.solver, HarmonicSolver::Multigrid);
  EXPECT_EQ(parseScenario(kGood, "good.yaml").agents[0].purpose.solver, HarmonicSolver::Automatic);
}

TEST(Scenario, CoarseStepIsWarnedAbout) {
  const Scenario s = parseScenario(replace(kGood, "dt: 0.01", "dt: 0.5"), "ok.yaml");
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings[0].find("run.dt"), std::string::npos);
  EXPECT_TRUE(parseScenario(kGood, "ok.yaml").warnings.empty());
}

TEST(Scenario, EveryShippedScenarioLoads) {
  for (const char* name : {"case1-swap", "case2-linear", "case2-sinusoidal", "case2-exponential", "case3-swap-3d",
                           "case4-triangle-all-cooperative", "case4-triangle-d2-non-cooperative", "case5-lanes",
                           "case6-no-circulation", "case6-circulation", "circle-8", "circle-16", "circle-32"}) {
    const std::string path = std::string(SWIRL_SOURCE_DIR) + "/scenarios/paper/" + name + ".yaml";
    EXPECT_NO_THROW(loadScenario(path)) << path;
  }
}

}  // namespace
}  // namespace swirl
