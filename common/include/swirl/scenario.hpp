#pragma once
// The scenario model: workspace, obstacles, agents and run settings, and its YAML loader.
// Every key is documented with its unit in docs/scenarios.md.

#include "swirl/controller.hpp"
#include "swirl/geometry.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace swirl {

enum class Integrator { Euler, RK4 };

/// What trajectories.csv holds (docs/recording.md). The summary, the events and every metric see every step,
/// whatever is recorded.
struct RecordSettings {
  long every = 1;            ///< a row per agent at every this many steps (step index divisible by it), >= 1
  bool trajectories = true;  ///< false: no rows at all
};

struct RunSettings {
  double dt = 0.01;                  ///< time step [s]
  double duration = 60.0;            ///< longest run [s]
  Integrator integrator = Integrator::Euler;
  double arrival_tolerance = 0.05;   ///< arrived when |x - C| <= this [m]
  double deadlock_window = 10.0;     ///< stalled after this long without progress [s] (world_model.hpp)
  double deadlock_min_progress = 0.05;  ///< progress that counts: this much closer to the goal [m]
  double curvature_min_speed = 0.01;    ///< curvature is measured only above this speed [m/s]
  RecordSettings record;
};

/// Which of the agent keys that default from others were given: sensing_range (else delta) and target_radius
/// (else radius + sensing_range).
struct GivenKeys {
  bool sensing_range = false;
  bool target_radius = false;
};

struct Scenario {
  std::string name;
  std::string source;           ///< the file it came from, for messages
  int dimension = 2;            ///< 2 or 3; 2-D scenes live in the z = 0 plane
  Vec3 workspace_min = Vec3::Constant(-10.0);
  Vec3 workspace_max = Vec3::Constant(10.0);
  std::vector<Obstacle> obstacles;
  std::vector<AgentParams> agents;
  AgentParams agent_defaults;   ///< agent_defaults as given, with the circulation axis
  GivenKeys defaults_given;     ///< which of agent_defaults' defaulted keys the file gives
  RunSettings run;
  std::vector<std::string> warnings;  ///< advice that does not stop the run (e.g. dt too coarse for delta)
};

/// Bad user input: names the file, the line, the field and the offending value.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string field, std::string value, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based; 0 when unknown
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string value_;
};

/// Reads and validates a scenario file. Throws ScenarioError.
Scenario loadScenario(const std::string& path);

/// Parses and validates scenario text; `source` names it in messages. Throws ScenarioError.
Scenario parseScenario(const std::string& text, const std::string& source);

/// The agent defaults used when a scenario leaves a key out.
AgentParams defaultAgentParams();

/// An agent that the scenario does not list (one added mid-run): the scenario's agent_defaults with this id,
/// start and goal, completed as the loader completes listed agents.
AgentParams agentFromDefaults(const Scenario& scenario, int id, const Vec3& start, const Vec3& goal);

/// One agent given as a YAML mapping with the agent keys (`{id: 9, start: [1, 2], goal: [3, 4]}`), on top of the
/// scenario's agent_defaults; checked against the workspace and obstacles. Throws ScenarioError naming `source`.
AgentParams parseAgentSpec(const Scenario& scenario, const std::string& text, const std::string& source);

/// True when some agent of the scenario, or its agent_defaults (the agents added mid-run), has a motion model other
/// than the single integrator. Such a scene runs on the robot wire (docs/interface.md).
bool hasRobots(const Scenario& scenario);

/// True when some agent of the scenario, or its agent_defaults, is not a disc (shape.hpp).
bool hasShapes(const Scenario& scenario);

/// True for a scene on the robot wire (docs/interface.md): one with robots or with shapes. Its sensing samples carry
/// each agent's motion, and the nearest points of every pair where a body is not a disc.
inline bool onRobotWire(const Scenario& scenario) { return hasRobots(scenario) || hasShapes(scenario); }

/// The motion model, limits and speed cap the world moves agent `id` by: its entry's, or agent_defaults' for an
/// agent the scenario does not list. (An announcement does not carry them.)
AgentParams worldMotion(const Scenario& scenario, int id);

/// Empty when the world moves `agent` by its own motion model and limits (worldMotion()); else why not.
std::string unknownToTheWorld(const Scenario& scenario, const AgentParams& agent);

/// Fills what depends on other keys: sensing_range defaults to delta, target_radius to radius + sensing_range,
/// and the exponential cut-off is the ring width.
void completeAgent(AgentParams& agent, const GivenKeys& given);

}  // namespace swirl
