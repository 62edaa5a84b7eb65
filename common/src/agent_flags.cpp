#include "swirl/agent_flags.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace swirl {
namespace {

const AgentParams* listedAgent(const Scenario& scenario, int id) {
  for (const AgentParams& a : scenario.agents)
    if (a.id == id) return &a;
  return nullptr;
}

std::vector<AgentParams> hostedAgents(const AgentFlags& flags, const Scenario& scenario) {
  if (!flags.one_agent_flags.empty())
    throw FlagError("--ids", "hosts the scenario's own agents; " + flags.one_agent_flags.front() +
                                 " is for one agent per process");
  if (!flags.has_scenario) throw FlagError("--ids", "needs --scenario, which lists the agents");
  std::vector<AgentParams> agents;
  for (int k : parseIdList(flags.ids)) {
    const AgentParams* a = listedAgent(scenario, k);
    if (!a) throw FlagError("--ids", "agent " + std::to_string(k) + " is not in the scenario " + scenario.source);
    agents.push_back(*a);
  }
  return agents;
}

AgentParams oneAgent(const AgentFlags& flags, const Scenario& scenario) {
  int id = flags.id;
  AgentParams p;
  bool found = false;
  if (const AgentParams* a = listedAgent(scenario, id); a && flags.has_scenario) {
    p = *a;
    found = true;
  }
  if (!flags.spec.empty()) {
    p = parseAgentSpec(scenario, flags.spec, "--spec");
    if (id >= 0 && id != p.id) throw FlagError("--id", "differs from the id in --spec");
    id = p.id;
    found = true;
  }
  if (id < 0) throw FlagError("--id", "is required");
  if (!found && (flags.start.empty() || flags.goal.empty()))
    throw FlagError("--start/--goal", "agent " + std::to_string(id) + " is not in the scenario: give --start and --goal");
  if (!found) p = agentFromDefaults(scenario, id, Vec3::Zero(), Vec3::Zero());
  if (!flags.start.empty()) p.start = parseVectorFlag("--start", flags.start, scenario.dimension);
  if (!flags.goal.empty()) p.goal = parseVectorFlag("--goal", flags.goal, scenario.dimension);
  return p;
}

WeightProfile profileNamed(const std::string& name) {
  if (name == "linear") return WeightProfile::Linear;
  if (name == "sinusoidal") return WeightProfile::Sinusoidal;
  if (name == "exponential") return WeightProfile::Exponential;
  throw FlagError("--profile", "'" + name + "' is not linear, sinusoidal or exponential");
}

void applyOverrides(const AgentFlags& flags, const std::optional<Vec3>& constant, AgentParams& p) {
  if (flags.radius && p.shape.kind != ShapeKind::Disc)
    throw FlagError("--radius", "agent " + std::to_string(p.id) +
                                    " is a capsule or a box: its size is its shape's, in the scenario");
  if (flags.radius) p.radius = *flags.radius;
  if (flags.delta) p.weight.delta = *flags.delta;
  if (!flags.profile.empty()) p.weight.profile = profileNamed(flags.profile);
  if (flags.kg) p.purpose.kg = *flags.kg;
  if (flags.prf_max_speed) p.purpose.max_speed = *flags.prf_max_speed;
  if (constant) {
    p.purpose.kind = PurposeKind::Constant;
    p.purpose.velocity = *constant;
  }
  if (flags.kr) p.crf.kr = *flags.kr;
  if (flags.kt) p.crf.kt = *flags.kt;
  if (flags.max_speed) p.max_speed = *flags.max_speed;
  if (flags.non_cooperative) p.cooperative = false;
  if (flags.no_circulation) p.circulation = false;
  if (flags.delta) p.sensing_range = *flags.delta;  // the ring follows delta unless given
  if (flags.sensing_range) p.sensing_range = *flags.sensing_range;
  GivenKeys given;
  given.sensing_range = true;  // set above, or the agent's own
  completeAgent(p, given);
}

}  // namespace

std::vector<AgentParams> agentsFromFlags(const AgentFlags& flags, const Scenario& scenario) {
  std::vector<AgentParams> agents =
      flags.ids.empty() ? std::vector<AgentParams>{oneAgent(flags, scenario)} : hostedAgents(flags, scenario);
  std::optional<Vec3> constant;
  if (!flags.velocity.empty()) {
    constant = parseVectorFlag("--velocity", flags.velocity, scenario.dimension);
    if (constant->norm() == 0.0) throw FlagError("--velocity", "must not be zero");
  }
  for (AgentParams& p : agents) applyOverrides(flags, constant, p);  // they apply to every hosted agent
  return agents;
}

std::vector<int> parseIdList(const std::string& text) {
  std::vector<int> ids;
  std::stringstream in(text);
  std::string part;
  const auto number = [&](const std::string& t) {
    std::size_t used = 0;
    int v = -1;
    try {
      v = std::stoi(t, &used);
    } catch (const std::exception&) {
    }
    if (used != t.size() || v < 0) throw FlagError("--ids", "'" + text + "': '" + t + "' is not an id >= 0");
    return v;
  };
  while (std::getline(in, part, ',')) {
    const auto dash = part.find('-', 1);
    const int a = number(part.substr(0, dash)), b = dash == std::string::npos ? a : number(part.substr(dash + 1));
    if (b < a) throw FlagError("--ids", "'" + text + "': the range '" + part + "' is backwards");
    if (static_cast<long>(ids.size()) + (b - a) > 100000) throw FlagError("--ids", "more than 100,000 ids");
    for (int k = a; k <= b; ++k) ids.push_back(k);
  }
  std::sort(ids.begin(), ids.end());
  if (ids.empty()) throw FlagError("--ids", "'" + text + "' names no id");
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) throw FlagError("--ids", "'" + text + "' names an id twice");
  return ids;
}

Vec3 parseVectorFlag(const std::string& flag, const std::string& text, int dimension) {
  std::stringstream in(text);
  std::string part;
  std::vector<double> v;
  while (std::getline(in, part, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw FlagError(flag, "'" + text + "' is not a list of numbers");
    }
    if (!std::isfinite(v.back())) throw FlagError(flag, "'" + text + "' has a non-finite number");
  }
  if (static_cast<int>(v.size()) != dimension)
    throw FlagError(flag, "'" + text + "' needs " + std::to_string(dimension) + " numbers");
  Vec3 out = Vec3::Zero();
  for (int i = 0; i < dimension; ++i) out[i] = v[i];
  return out;
}

}  // namespace swirl
