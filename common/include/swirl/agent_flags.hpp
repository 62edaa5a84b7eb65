#pragma once
// An agent from command-line flags: what swirl_agent's flags say, turned into AgentParams on top of a scenario.
// The flags arrive here as text and optional numbers; the program's parser only collects them.

#include "swirl/controller.hpp"
#include "swirl/scenario.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swirl {

/// A flag that cannot be used as given. flag() names it; what() says why, with the value.
class FlagError : public std::runtime_error {
 public:
  FlagError(std::string flag, const std::string& why) : std::runtime_error(why), flag_(std::move(flag)) {}
  const std::string& flag() const { return flag_; }

 private:
  std::string flag_;
};

/// swirl_agent's flags that describe agents. Empty text and empty optionals are flags not given.
struct AgentFlags {
  bool has_scenario = false;  ///< --scenario was given: its agents can be named by id
  int id = -1;                ///< --id
  std::string ids;            ///< --ids: host mode, the scenario's agents by id ("0-999", "0-9,20")
  std::string spec;           ///< --spec: one agent as a YAML mapping of agent keys
  std::string start, goal;    ///< --start, --goal: "x,y" or "x,y,z" [m]
  std::string velocity;       ///< --velocity: a constant purpose field [m/s]
  std::string profile;        ///< --profile: linear, sinusoidal or exponential
  std::optional<double> radius, delta, sensing_range, kg, prf_max_speed, kr, kt, max_speed;
  bool non_cooperative = false;
  bool no_circulation = false;
  std::vector<std::string> one_agent_flags;  ///< the flags given that only make sense for one agent (for --ids)
};

/// The agents the flags describe, over `scenario` (its dimension, defaults and listed agents): the scenario's
/// agents named by --ids, or one agent from --id, --spec, --start and --goal. The overrides (--radius, --kr, ...)
/// apply to every one. Throws FlagError, or ScenarioError for a bad --spec.
std::vector<AgentParams> agentsFromFlags(const AgentFlags& flags, const Scenario& scenario);

/// "0-999", "3", "0-9,20,30-39" into sorted ids; throws FlagError naming --ids.
std::vector<int> parseIdList(const std::string& text);

/// "x,y" or "x,y,z" into a vector of `dimension` components; throws FlagError naming `flag`.
Vec3 parseVectorFlag(const std::string& flag, const std::string& text, int dimension);

}  // namespace swirl
