#include "scenario_reader.hpp"

#include "swirl/dynamics.hpp"
#include "swirl/geometry.hpp"
#include "swirl/safety.hpp"
#include "swirl/sensing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace swirl::detail {
namespace {

/// Line of agents[i].key, or of agents[i] when the key is absent.
int agentLine(const YAML::Node& agents, std::size_t i, const char* key) {
  const YAML::Node a = agents[i];
  return Reader::line(a[key] ? a[key] : a);
}

/// True when agent `a`'s body centred at `x` comes within `margin` of the obstacle (touching counts): its true
/// shape's outline.
bool bodyHitsObstacle(const AgentParams& a, const Vec3& x, const Obstacle& ob, double margin = 0.0) {
  if (a.shape.kind == ShapeKind::Disc) return ballHitsObstacle(ob, x, a.radius + margin);
  return obstacleGap(bodyOf(a, x), ob) <= margin;
}

/// True when agent `a`'s goal `x` lies in the obstacle for every way its body may face there: a body that turns
/// with its pose (a capsule or box unicycle) may arrive facing any way, so only the disc inside it at every heading
/// (of its contact radius) counts.
bool goalHitsObstacle(const AgentParams& a, const Vec3& x, const Obstacle& ob) {
  if (turnsWithPose(a)) return ballHitsObstacle(ob, x, contactRadius(a.shape, a.radius));
  return bodyHitsObstacle(a, x, ob);
}

/// The gap between agents a and b at their starts [m], negative in overlap: between their true shapes.
double startGap(const AgentParams& a, const AgentParams& b) { return bodyGap(bodyOf(a, a.start), bodyOf(b, b.start)); }

/// Agent i against the obstacles: its start disc outside them; its goal (a point goal only) outside them, and a
/// warning where its target zone meets one (eq. 3).
void checkAgainstObstacles(const Reader& r, const YAML::Node& agents, std::size_t i, Scenario& s) {
  const AgentParams& a = s.agents[i];
  const std::string field = "agents[" + std::to_string(i) + "]";
  const int dim = s.dimension;
  const bool point_goal = a.purpose.kind != PurposeKind::Constant;
  for (std::size_t o = 0; o < s.obstacles.size(); ++o) {
    const Obstacle& ob = s.obstacles[o];
    if (bodyHitsObstacle(a, a.start, ob))
      throw ScenarioError(r.source(), agentLine(agents, i, "start"), field + ".start", showVec(a.start, dim),
                          "the agent's body at its start overlaps obstacles[" + std::to_string(o) + "]");
    if (hasInertia(a) && bodyHitsObstacle(a, a.start, ob, kSafetyMargin))
      throw ScenarioError(r.source(), agentLine(agents, i, "start"), field + ".start", showVec(a.start, dim),
                          std::string("a ") + modelName(a.dynamics.kind) + " must start more than the safety margin "
                          "(1e-6 m) from obstacles[" + std::to_string(o) + "]: closer, it could never move");
    if (point_goal) {
      if (goalHitsObstacle(a, a.goal, ob))
        throw ScenarioError(r.source(), agentLine(agents, i, "goal"), field + ".goal", showVec(a.goal, dim),
                            "the goal is inside obstacles[" + std::to_string(o) + "] (eq. 3: O and T_i disjoint)");
      if (ballHitsObstacle(ob, a.goal, a.target_radius))
        s.warnings.push_back(r.source() + ":" + std::to_string(agentLine(agents, i, "goal")) + ": " + field +
                             ".goal: " + showVec(a.goal, dim) + ": the target zone T_i (radius " +
                             showNumber(a.target_radius) + ") meets obstacles[" + std::to_string(o) +
                             "]; eq. 3 needs O and T_i disjoint, so the convergence guarantee does not hold");
    }
  }
}

/// Agent i against the agents listed before it: discs apart at the start, and a warning where target zones meet.
void checkAgainstEarlierAgents(const Reader& r, const YAML::Node& agents, std::size_t i, Scenario& s) {
  const AgentParams& a = s.agents[i];
  const std::string field = "agents[" + std::to_string(i) + "]";
  const int dim = s.dimension;
  const bool point_goal = a.purpose.kind != PurposeKind::Constant;
  for (std::size_t j = 0; j < i; ++j) {
    const AgentParams& b = s.agents[j];
    const double gap = startGap(a, b);
    if (gap < 0.0)
      throw ScenarioError(r.source(), agentLine(agents, i, "start"), field + ".start", showVec(a.start, dim),
                          "the body overlaps agent " + std::to_string(b.id) + "'s start by " + showNumber(-gap));
    if ((hasInertia(a) || hasInertia(b)) && gap <= kSafetyMargin)
      throw ScenarioError(r.source(), agentLine(agents, i, "start"), field + ".start", showVec(a.start, dim),
                          "within the safety margin (1e-6 m) of agent " + std::to_string(b.id) +
                              "'s start, with a robot among the two: it could never move");
    if (point_goal && b.purpose.kind != PurposeKind::Constant) {
      const double zone_gap = (a.goal - b.goal).norm() - a.target_radius - b.target_radius;
      if (zone_gap < 0.0)
        s.warnings.push_back(r.source() + ":" + std::to_string(agentLine(agents, i, "goal")) + ": " + field +
                             ".goal: " + showVec(a.goal, dim) + ": the target zone T_i meets agent " +
                             std::to_string(b.id) + "'s by " + showNumber(-zone_gap) +
                             " m; eq. 3 needs disjoint target zones, so the convergence guarantee does not hold");
    }
  }
}

/// One warning for every agent whose estimated step v dt outruns delta/10 (discs may stride over the shell).
std::string strideWarning(const Reader& r, double dt, const std::vector<int>& striding, double longest_step,
                          double tightest) {
  std::string who = striding.size() == 1 ? "agent " + std::to_string(striding[0])
                                         : std::to_string(striding.size()) + " agents (";
  if (striding.size() > 1) {
    for (std::size_t k = 0; k < std::min<std::size_t>(3, striding.size()); ++k)
      who += (k ? ", " : "") + std::to_string(striding[k]);
    who += striding.size() > 3 ? " and " + std::to_string(striding.size() - 3) + " more)" : ")";
  }
  return r.source() + ": run.dt: " + showNumber(dt) + " moves " + who + " up to " + showNumber(longest_step) +
         " m a step, more than delta/10 = " + showNumber(tightest) + "; discs may stride over the interaction shell";
}

}  // namespace

void validate(const Reader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node agents = root["agents"];
  const int dim = s.dimension;
  const auto inBounds = [&](const Vec3& p) {
    for (int k = 0; k < dim; ++k)
      if (p[k] < s.workspace_min[k] || p[k] > s.workspace_max[k]) return false;
    return true;
  };
  std::set<int> ids;
  std::vector<int> striding;  // agents whose step outruns delta/10, told in one warning
  double longest_step = 0.0, tightest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const AgentParams& a = s.agents[i];
    const std::string field = "agents[" + std::to_string(i) + "]";
    if (!ids.insert(a.id).second)
      throw ScenarioError(r.source(), agentLine(agents, i, "id"), field + ".id", std::to_string(a.id), "duplicate id");
    if (!inBounds(a.start))
      throw ScenarioError(r.source(), agentLine(agents, i, "start"), field + ".start", showVec(a.start, dim),
                          "outside the workspace");
    if (!inBounds(a.goal))
      throw ScenarioError(r.source(), agentLine(agents, i, "goal"), field + ".goal", showVec(a.goal, dim),
                          "outside the workspace");
    if (a.purpose.kind == PurposeKind::Constant && a.purpose.velocity.norm() == 0.0)
      throw ScenarioError(r.source(), agentLine(agents, i, "prf"), field + ".prf.velocity", "0",
                          "a constant purpose field needs a non-zero velocity");
    const double ring = a.radius + a.sensing_range;
    const bool point_goal = a.purpose.kind != PurposeKind::Constant;
    if (a.purpose.kind == PurposeKind::Harmonic) {
      double cells = 1.0;
      for (int k = 0; k < dim; ++k) cells *= std::ceil((s.workspace_max[k] - s.workspace_min[k]) / a.purpose.cell);
      if (cells > 4e6)
        throw ScenarioError(r.source(), agentLine(agents, i, "prf"), field + ".prf.cell", showNumber(a.purpose.cell),
                            "the workspace would need " + showNumber(cells) + " cells; at most 4e6 per agent");
    }
    if (point_goal && a.target_radius < ring - 1e-12)
      throw ScenarioError(r.source(), agentLine(agents, i, "target_radius"), field + ".target_radius",
                          showNumber(a.target_radius),
                          "the target zone T_i must contain the ring D'_i (eq. 3): needs >= radius + sensing_range = " +
                              showNumber(ring));
    if (a.dynamics.kind == DynamicsKind::Unicycle && dim != 2)
      throw ScenarioError(r.source(), agentLine(agents, i, "dynamics"), field + ".dynamics.model", "unicycle",
                          "a unicycle moves in the plane: it needs dimension 2");
    if (a.dynamics.kind != DynamicsKind::SingleIntegrator && s.run.integrator == Integrator::RK4)
      throw ScenarioError(r.source(), agentLine(agents, i, "dynamics"), field + ".dynamics.model",
                          modelName(a.dynamics.kind),
                          "run.integrator rk4 integrates single integrators only; a robot's held command is "
                          "integrated exactly with run.integrator euler");
    checkAgainstObstacles(r, agents, i, s);
    checkAgainstEarlierAgents(r, agents, i, s);
    // A step of v*dt must stay well below delta/10 or discs stride over the interaction shell (docs/design.md).
    const double v_guess = a.purpose.kind == PurposeKind::Constant
                               ? a.purpose.velocity.norm()
                               : std::min(a.purpose.max_speed, a.purpose.kg * (a.goal - a.start).norm());
    const double v_est = std::min(a.max_speed, v_guess);
    if (v_est * s.run.dt > a.weight.delta / 10.0) {
      striding.push_back(a.id);
      longest_step = std::max(longest_step, v_est * s.run.dt);
      tightest = std::min(tightest, a.weight.delta / 10.0);
    }
  }
  if (!striding.empty()) s.warnings.push_back(strideWarning(r, s.run.dt, striding, longest_step, tightest));
  // A body with inertia cannot keep clear of one that does not see it: the braking guarantee needs mutual sensing.
  double narrowest = std::numeric_limits<double>::infinity(), widest = 0.0;
  bool inertia = false;
  for (const AgentParams& a : s.agents) {
    narrowest = std::min(narrowest, a.sensing_range);
    widest = std::max(widest, a.sensing_range);
    inertia = inertia || a.dynamics.kind != DynamicsKind::SingleIntegrator;
  }
  if (inertia && narrowest < widest)
    s.warnings.push_back(r.source() + ": agents with dynamics and sensing_range from " + showNumber(narrowest) +
                         " to " + showNumber(widest) +
                         " m: a pair that only one of them senses is not covered by the braking guarantee "
                         "(docs/design.md, \"Robots\")");
}


}  // namespace swirl::detail
