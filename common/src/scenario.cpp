#include "swirl/scenario.hpp"

#include "swirl/stillness.hpp"
#include "swirl/validation.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>

namespace swirl {

ScenarioError::ScenarioError(std::string file, int line, std::string field, std::string value,
                             const std::string& message)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + field + ": " + message +
                         (value.empty() ? std::string() : " (got " + value + ")")),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      value_(std::move(value)) {}

AgentParams defaultAgentParams() { return AgentParams{}; }

namespace {

std::string show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::string showNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string showVec(const Vec3& v, int dim) {
  std::ostringstream s;
  s.precision(10);
  s << "[";
  for (int i = 0; i < dim; ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

/// Reads typed values from YAML nodes, and throws ScenarioError naming file, line, field and value.
class Reader {
 public:
  Reader(std::string source, int dimension) : source_(std::move(source)), dimension_(dimension) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& message) const {
    throw ScenarioError(source_, line(node), field, show(node), message);
  }
  [[noreturn]] void failValue(const YAML::Node& node, const std::string& field, const std::string& value,
                              const std::string& message) const {
    throw ScenarioError(source_, line(node), field, value, message);
  }
  static int line(const YAML::Node& node) { return node.IsDefined() ? node.Mark().line + 1 : 0; }

  void requireMap(const YAML::Node& node, const std::string& field, std::initializer_list<const char*> allowed) const {
    if (!node.IsMap()) fail(node, field, "must be a mapping");
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, field, "every key must be a plain name");
      const std::string key = it->first.as<std::string>();
      const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* k) { return key == k; });
      if (!known) {
        std::string list;
        for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
        throw ScenarioError(source_, line(it->first), join(field, key), "'" + key + "'",
                            "unknown key; expected one of: " + list);
      }
    }
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "must be a number");
    double v = 0.0;
    if (!YAML::convert<double>::decode(node, v) || !std::isfinite(v)) fail(node, field, "must be a finite number");
    return v;
  }
  double positive(const YAML::Node& node, const std::string& field) const {
    const double v = number(node, field);
    if (!(v > 0.0)) fail(node, field, "must be > 0");
    return v;
  }
  double nonNegative(const YAML::Node& node, const std::string& field) const {
    const double v = number(node, field);
    if (v < 0.0) fail(node, field, "must be >= 0");
    return v;
  }
  /// A speed limit: a positive number, or `none` / null for no limit.
  double limit(const YAML::Node& node, const std::string& field) const {
    if (node.IsNull() || (node.IsScalar() && node.Scalar() == "none")) return kUnlimited;
    return positive(node, field);
  }
  int integer(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "must be an integer");
    long long v = 0;
    if (!YAML::convert<long long>::decode(node, v)) fail(node, field, "must be an integer");
    if (v < 0 || v > 2147483647LL) fail(node, field, "must be in [0, 2147483647]");
    return static_cast<int>(v);
  }
  bool boolean(const YAML::Node& node, const std::string& field) const {
    bool v = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) fail(node, field, "must be true or false");
    return v;
  }
  std::string word(const YAML::Node& node, const std::string& field, std::initializer_list<const char*> allowed) const {
    if (!node.IsScalar()) fail(node, field, "must be a word");
    const std::string v = node.Scalar();
    std::string list;
    for (const char* k : allowed) {
      if (v == k) return v;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    fail(node, field, "must be one of: " + list);
  }
  /// A point or vector with exactly `dimension` components; z = 0 in 2-D.
  Vec3 vec(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || static_cast<int>(node.size()) != dimension_)
      fail(node, field, "must be a list of " + std::to_string(dimension_) + " numbers");
    Vec3 v = Vec3::Zero();
    for (int i = 0; i < dimension_; ++i) v[i] = number(node[i], field + "[" + std::to_string(i) + "]");
    return v;
  }
  Vec3 vec3(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 3) fail(node, field, "must be a list of 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = number(node[i], field + "[" + std::to_string(i) + "]");
    return v;
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }
  const std::string& source() const { return source_; }
  int dimension() const { return dimension_; }

 private:
  std::string source_;
  int dimension_;
};

const std::initializer_list<const char*> kAgentKeys = {
    "id",    "radius", "delta",       "beta",      "sensing_range", "target_radius", "start", "goal", "profile",
    "contact_weight", "crf", "prf", "guard", "cooperative", "circulation", "max_speed", "safety"};

/// Applies the agent keys present in `node` on top of `a`. `with_identity` allows id, start and goal.
void readAgentKeys(const Reader& r, const YAML::Node& node, const std::string& field, AgentParams& a,
                   bool with_identity, bool& has_sensing_range, bool& has_target_radius) {
  if (with_identity) {
    r.requireMap(node, field, kAgentKeys);
  } else {
    r.requireMap(node, field,
                 {"radius", "delta", "beta", "sensing_range", "target_radius", "profile", "contact_weight", "crf",
                  "prf", "guard", "cooperative", "circulation", "max_speed", "safety"});
  }
  const auto f = [&](const char* key) { return Reader::join(field, key); };
  if (node["id"]) a.id = r.integer(node["id"], f("id"));
  if (node["radius"]) a.radius = r.positive(node["radius"], f("radius"));
  if (node["delta"]) a.weight.delta = r.positive(node["delta"], f("delta"));
  if (node["beta"]) {
    a.weight.beta = r.number(node["beta"], f("beta"));
    if (!(a.weight.beta > 0.0 && a.weight.beta < 1.0)) r.fail(node["beta"], f("beta"), "must be in (0, 1)");
  }
  if (node["sensing_range"]) {
    a.sensing_range = r.positive(node["sensing_range"], f("sensing_range"));
    has_sensing_range = true;
  }
  if (node["target_radius"]) {
    a.target_radius = r.positive(node["target_radius"], f("target_radius"));
    has_target_radius = true;
  }
  if (node["start"]) a.start = r.vec(node["start"], f("start"));
  if (node["goal"]) a.goal = r.vec(node["goal"], f("goal"));
  if (node["profile"]) {
    const std::string p = r.word(node["profile"], f("profile"), {"linear", "sinusoidal", "exponential"});
    a.weight.profile = p == "linear"       ? WeightProfile::Linear
                       : p == "sinusoidal" ? WeightProfile::Sinusoidal
                                           : WeightProfile::Exponential;
  }
  if (node["contact_weight"]) {
    const std::string c = r.word(node["contact_weight"], f("contact_weight"), {"barrier", "paper"});
    a.weight.contact = c == "barrier" ? ContactWeight::Barrier : ContactWeight::Paper;
  }
  if (const YAML::Node crf = node["crf"]) {
    r.requireMap(crf, f("crf"), {"form", "kr", "kt"});
    if (crf["form"])
      a.crf.form = r.word(crf["form"], f("crf.form"), {"linear", "unit"}) == "linear" ? CrfForm::Linear : CrfForm::Unit;
    if (crf["kr"]) a.crf.kr = r.nonNegative(crf["kr"], f("crf.kr"));
    if (crf["kt"]) a.crf.kt = r.nonNegative(crf["kt"], f("crf.kt"));
  }
  if (const YAML::Node prf = node["prf"]) {
    r.requireMap(prf, f("prf"), {"kind", "kg", "max_speed", "velocity", "cell", "map", "boundary", "solver"});
    if (prf["kind"]) {
      const std::string k = r.word(prf["kind"], f("prf.kind"), {"attractor", "constant", "harmonic"});
      a.purpose.kind = k == "attractor" ? PurposeKind::Attractor
                       : k == "constant" ? PurposeKind::Constant
                                         : PurposeKind::Harmonic;
    }
    if (prf["cell"]) a.purpose.cell = r.positive(prf["cell"], f("prf.cell"));
    if (prf["map"]) a.purpose.known_map = r.word(prf["map"], f("prf.map"), {"unknown", "known"}) == "known";
    if (prf["boundary"])
      a.purpose.neumann = r.word(prf["boundary"], f("prf.boundary"), {"dirichlet", "neumann"}) == "neumann";
    if (prf["solver"]) {
      const std::string k = r.word(prf["solver"], f("prf.solver"), {"auto", "direct", "multigrid"});
      a.purpose.solver = k == "direct"      ? HarmonicSolver::Direct
                         : k == "multigrid" ? HarmonicSolver::Multigrid
                                            : HarmonicSolver::Automatic;
    }
    if (prf["kg"]) a.purpose.kg = r.positive(prf["kg"], f("prf.kg"));
    if (prf["max_speed"]) a.purpose.max_speed = r.limit(prf["max_speed"], f("prf.max_speed"));
    if (prf["velocity"]) a.purpose.velocity = r.vec(prf["velocity"], f("prf.velocity"));
  }
  if (const YAML::Node guard = node["guard"]) {
    r.requireMap(guard, f("guard"), {"gain", "epsilon"});
    if (guard["gain"]) a.guard.gain = r.nonNegative(guard["gain"], f("guard.gain"));
    if (guard["epsilon"]) a.guard.epsilon = r.nonNegative(guard["epsilon"], f("guard.epsilon"));
  }
  if (node["cooperative"]) a.cooperative = r.boolean(node["cooperative"], f("cooperative"));
  if (node["circulation"]) a.circulation = r.boolean(node["circulation"], f("circulation"));
  if (node["max_speed"]) a.max_speed = r.limit(node["max_speed"], f("max_speed"));
  if (node["safety"]) a.safety = r.boolean(node["safety"], f("safety"));
}

Obstacle readObstacle(const Reader& r, const YAML::Node& node, const std::string& field) {
  if (!node.IsMap() || !node["type"]) r.fail(node, field, "must be a mapping with a 'type'");
  const std::string type = r.word(node["type"], field + ".type", {"circle", "sphere", "box", "polygon", "wall"});
  const auto f = [&](const char* key) { return Reader::join(field, key); };
  if (type == "circle" || type == "sphere") {
    r.requireMap(node, field, {"type", "center", "radius"});
    if (!node["center"] || !node["radius"]) r.fail(node, field, type + " needs center and radius");
    return Sphere{r.vec(node["center"], f("center")), r.positive(node["radius"], f("radius"))};
  }
  if (type == "box") {
    r.requireMap(node, field, {"type", "min", "max"});
    if (!node["min"] || !node["max"]) r.fail(node, field, "box needs min and max");
    Box b{r.vec(node["min"], f("min")), r.vec(node["max"], f("max"))};
    if (r.dimension() == 2) {
      b.min.z() = -1.0;
      b.max.z() = 1.0;
    }
    for (int i = 0; i < r.dimension(); ++i)
      if (!(b.max[i] > b.min[i])) r.fail(node["max"], f("max"), "every component must exceed min's");
    return b;
  }
  if (type == "polygon") {
    r.requireMap(node, field, {"type", "vertices"});
    if (r.dimension() != 2) r.fail(node["type"], f("type"), "polygons are 2-D only; use box or sphere in 3-D");
    const YAML::Node v = node["vertices"];
    if (!v || !v.IsSequence() || v.size() < 3) r.fail(v ? v : node, f("vertices"), "needs at least 3 vertices");
    ConvexPolygon p;
    for (std::size_t i = 0; i < v.size(); ++i) p.vertices.push_back(r.vec(v[i], f("vertices") + "[" + std::to_string(i) + "]"));
    // Orientation and convexity: every turn must have the same sign.
    double area = 0.0;
    const std::size_t n = p.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& a = p.vertices[i];
      const Vec3& b = p.vertices[(i + 1) % n];
      area += a.x() * b.y() - b.x() * a.y();
    }
    if (std::abs(area) < 1e-12) r.fail(v, f("vertices"), "polygon has no area");
    if (area < 0.0) std::reverse(p.vertices.begin(), p.vertices.end());
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 e1 = p.vertices[(i + 1) % n] - p.vertices[i];
      const Vec3 e2 = p.vertices[(i + 2) % n] - p.vertices[(i + 1) % n];
      if (e1.x() * e2.y() - e1.y() * e2.x() < -1e-12) r.fail(v, f("vertices"), "polygon must be convex");
    }
    return p;
  }
  r.requireMap(node, field, {"type", "point", "normal"});
  if (!node["point"] || !node["normal"]) r.fail(node, field, "wall needs point and normal");
  const Vec3 n = r.vec(node["normal"], f("normal"));
  if (n.norm() < 1e-12) r.fail(node["normal"], f("normal"), "must not be zero");
  return HalfSpace{r.vec(node["point"], f("point")), n.normalized()};
}

/// Line of agents[i].key, or of agents[i] when the key is absent.
int agentLine(const YAML::Node& agents, std::size_t i, const char* key) {
  const YAML::Node a = agents[i];
  return Reader::line(a[key] ? a[key] : a);
}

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
    for (std::size_t o = 0; o < s.obstacles.size(); ++o) {
      const Obstacle& ob = s.obstacles[o];
      if (ballHitsObstacle(ob, a.start, a.radius))
        throw ScenarioError(r.source(), agentLine(agents, i, "start"), field + ".start", showVec(a.start, dim),
                            "the agent's disc at its start overlaps obstacles[" + std::to_string(o) + "]");
      if (point_goal) {
        if (ballHitsObstacle(ob, a.goal, a.radius))
          throw ScenarioError(r.source(), agentLine(agents, i, "goal"), field + ".goal", showVec(a.goal, dim),
                              "the goal is inside obstacles[" + std::to_string(o) + "] (eq. 3: O and T_i disjoint)");
        if (ballHitsObstacle(ob, a.goal, a.target_radius))
          s.warnings.push_back(r.source() + ":" + std::to_string(agentLine(agents, i, "goal")) + ": " + field +
                               ".goal: " + showVec(a.goal, dim) + ": the target zone T_i (radius " +
                               showNumber(a.target_radius) + ") meets obstacles[" + std::to_string(o) +
                               "]; eq. 3 needs O and T_i disjoint, so the convergence guarantee does not hold");
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      const AgentParams& b = s.agents[j];
      const double gap = (a.start - b.start).norm() - a.radius - b.radius;
      if (gap < 0.0)
        throw ScenarioError(r.source(), agentLine(agents, i, "start"), field + ".start", showVec(a.start, dim),
                            "the disc overlaps agent " + std::to_string(b.id) + "'s start by " + showNumber(-gap));
      if (point_goal && b.purpose.kind != PurposeKind::Constant) {
        const double zone_gap = (a.goal - b.goal).norm() - a.target_radius - b.target_radius;
        if (zone_gap < 0.0)
          s.warnings.push_back(r.source() + ":" + std::to_string(agentLine(agents, i, "goal")) + ": " + field +
                               ".goal: " + showVec(a.goal, dim) + ": the target zone T_i meets agent " +
                               std::to_string(b.id) + "'s by " + showNumber(-zone_gap) +
                               " m; eq. 3 needs disjoint target zones, so the convergence guarantee does not hold");
      }
    }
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
  if (!striding.empty()) {
    std::string who = striding.size() == 1 ? "agent " + std::to_string(striding[0])
                                           : std::to_string(striding.size()) + " agents (";
    if (striding.size() > 1) {
      for (std::size_t k = 0; k < std::min<std::size_t>(3, striding.size()); ++k)
        who += (k ? ", " : "") + std::to_string(striding[k]);
      who += striding.size() > 3 ? " and " + std::to_string(striding.size() - 3) + " more)" : ")";
    }
    s.warnings.push_back(r.source() + ": run.dt: " + showNumber(s.run.dt) + " moves " + who + " up to " +
                         showNumber(longest_step) + " m a step, more than delta/10 = " + showNumber(tightest) +
                         "; discs may stride over the interaction shell");
  }
}

}  // namespace

namespace {
Scenario parseScenarioUnguarded(const std::string& text, const std::string& source);

/// YAML keys are unique within a mapping, but the parser keeps one of two silently: refuse the second, naming it.
void rejectDuplicateKeys(const YAML::Node& node, const std::string& field, const std::string& source) {
  if (node.IsSequence()) {
    for (std::size_t k = 0; k < node.size(); ++k)
      rejectDuplicateKeys(node[k], field + "[" + std::to_string(k) + "]", source);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> first_line;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string key = it->first.Scalar();
    const int line = it->first.Mark().line + 1;
    const auto [seen, fresh] = first_line.emplace(key, line);
    const std::string path = field.empty() ? key : field + "." + key;
    if (!fresh)
      throw ScenarioError(source, line, path, "'" + key + "'",
                          "the key appears twice in one mapping (first on line " + std::to_string(seen->second) +
                              "); YAML keys must be unique");
    rejectDuplicateKeys(it->second, path, source);
  }
}
}  // namespace

Scenario parseScenario(const std::string& text, const std::string& source) {
  // A YAML conversion we did not foresee still names the file and the line (found by fuzzing, tests/fuzz).
  try {
    return parseScenarioUnguarded(text, source);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "(file)", "", e.msg);
  }
}

namespace {
Scenario parseScenarioUnguarded(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, e.mark.line + 1, "(file)", "", "not valid YAML: " + e.msg);
  }
  rejectDuplicateKeys(root, "", source);
  Reader top(source, 2);
  if (!root.IsMap()) top.fail(root, "(file)", "a scenario must be a mapping");
  top.requireMap(root, "", {"name", "dimension", "workspace", "circulation_axis", "run", "agent_defaults",
                            "obstacles", "agents"});

  Scenario s;
  s.source = source;
  s.name = root["name"] ? root["name"].as<std::string>() : source;
  if (root["dimension"]) {
    s.dimension = top.integer(root["dimension"], "dimension");
    if (s.dimension != 2 && s.dimension != 3) top.fail(root["dimension"], "dimension", "must be 2 or 3");
  }
  const Reader r(source, s.dimension);

  if (const YAML::Node ws = root["workspace"]) {
    r.requireMap(ws, "workspace", {"min", "max"});
    if (!ws["min"] || !ws["max"]) r.fail(ws, "workspace", "needs min and max");
    s.workspace_min = r.vec(ws["min"], "workspace.min");
    s.workspace_max = r.vec(ws["max"], "workspace.max");
    for (int i = 0; i < s.dimension; ++i)
      if (!(s.workspace_max[i] > s.workspace_min[i]))
        r.fail(ws["max"], "workspace.max", "every component must exceed workspace.min's");
  }
  if (s.dimension == 2) {
    s.workspace_min.z() = 0.0;
    s.workspace_max.z() = 0.0;
  }

  Vec3 axis = Vec3::UnitZ();
  if (const YAML::Node ax = root["circulation_axis"]) {
    if (s.dimension == 2) r.fail(ax, "circulation_axis", "is 3-D only: in 2-D circulation is always +90 degrees");
    axis = r.vec3(ax, "circulation_axis");
    if (axis.norm() < 1e-12) r.fail(ax, "circulation_axis", "must not be zero");
    axis.normalize();
  }

  if (const YAML::Node run = root["run"]) {
    r.requireMap(run, "run", {"dt", "duration", "integrator", "arrival_tolerance", "deadlock_window",
                              "deadlock_min_progress", "curvature_min_speed", "record"});
    if (run["dt"]) s.run.dt = r.positive(run["dt"], "run.dt");
    if (run["duration"]) s.run.duration = r.positive(run["duration"], "run.duration");
    if (run["integrator"])
      s.run.integrator = r.word(run["integrator"], "run.integrator", {"euler", "rk4"}) == "euler" ? Integrator::Euler
                                                                                                  : Integrator::RK4;
    if (run["arrival_tolerance"]) s.run.arrival_tolerance = r.positive(run["arrival_tolerance"], "run.arrival_tolerance");
    if (run["deadlock_window"]) s.run.deadlock_window = r.positive(run["deadlock_window"], "run.deadlock_window");
    if (run["deadlock_min_progress"])
      s.run.deadlock_min_progress = r.positive(run["deadlock_min_progress"], "run.deadlock_min_progress");
    if (run["curvature_min_speed"])
      s.run.curvature_min_speed = r.nonNegative(run["curvature_min_speed"], "run.curvature_min_speed");
    if (const YAML::Node record = run["record"]) {
      r.requireMap(record, "run.record", {"every", "trajectories"});
      if (record["every"]) {
        const int every = r.integer(record["every"], "run.record.every");
        if (every < 1) r.fail(record["every"], "run.record.every", "must be at least 1 (a row every this many steps)");
        s.run.record.every = every;
      }
      if (record["trajectories"]) s.run.record.trajectories = r.boolean(record["trajectories"], "run.record.trajectories");
    }
    if (s.run.dt > s.run.duration) r.fail(run["dt"], "run.dt", "must not exceed run.duration");
    // A stall is a window without progress; a verdict needs the window to outlast the time a body takes to count
    // as still (stillness.hpp) and to hold more than one step.
    if (run["deadlock_window"] && (s.run.deadlock_window <= kStillAfter || s.run.deadlock_window < 2.0 * s.run.dt))
      r.fail(run["deadlock_window"], "run.deadlock_window",
             "must be longer than " + std::to_string(static_cast<int>(kStillAfter)) +
                 " s (the time a body takes to count as still) and at least 2 run.dt");
  }

  AgentParams defaults = defaultAgentParams();
  bool default_range = false, default_target = false;
  if (const YAML::Node d = root["agent_defaults"]) readAgentKeys(r, d, "agent_defaults", defaults, false, default_range, default_target);

  if (const YAML::Node obs = root["obstacles"]) {
    if (!obs.IsSequence()) r.fail(obs, "obstacles", "must be a list");
    for (std::size_t i = 0; i < obs.size(); ++i) s.obstacles.push_back(readObstacle(r, obs[i], "obstacles[" + std::to_string(i) + "]"));
  }

  defaults.crf.axis = axis;
  s.agent_defaults = defaults;
  s.defaults_set_sensing_range = default_range;
  s.defaults_set_target_radius = default_target;

  const YAML::Node agents = root["agents"];
  if (!agents || !agents.IsSequence() || agents.size() == 0) r.fail(agents ? agents : root, "agents", "needs at least one agent");
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const std::string field = "agents[" + std::to_string(i) + "]";
    AgentParams a = defaults;
    bool has_range = default_range, has_target = default_target;
    readAgentKeys(r, agents[i], field, a, true, has_range, has_target);
    for (const char* key : {"id", "start", "goal"})
      if (!agents[i][key]) r.fail(agents[i], field + "." + key, "is required");
    completeAgent(a, has_range, has_target);
    a.crf.axis = axis;
    s.agents.push_back(a);
  }
  validate(r, root, s);
  for (std::string& w : passageWarnings(s)) s.warnings.push_back(std::move(w));
  return s;
}
}  // namespace

void completeAgent(AgentParams& a, bool has_sensing_range, bool has_target_radius) {
  if (!has_sensing_range) a.sensing_range = a.weight.delta;        // rho'_i = rho_i + delta_i by default
  if (!has_target_radius) a.target_radius = a.radius + a.sensing_range;  // the smallest T_i eq. 3 allows
  a.weight.cutoff = a.sensing_range;
}

AgentParams agentFromDefaults(const Scenario& scenario, int id, const Vec3& start, const Vec3& goal) {
  AgentParams a = scenario.agent_defaults;
  a.id = id;
  a.start = start;
  a.goal = goal;
  completeAgent(a, scenario.defaults_set_sensing_range, scenario.defaults_set_target_radius);
  return a;
}

AgentParams parseAgentSpec(const Scenario& scenario, const std::string& text, const std::string& source) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, e.mark.line + 1, "agent", "", "not valid YAML: " + e.msg);
  }
  rejectDuplicateKeys(node, "agent", source);
  const Reader r(source, scenario.dimension);
  AgentParams a = scenario.agent_defaults;
  bool has_range = scenario.defaults_set_sensing_range, has_target = scenario.defaults_set_target_radius;
  readAgentKeys(r, node, "agent", a, true, has_range, has_target);
  for (const char* key : {"id", "start", "goal"})
    if (!node[key]) r.fail(node, std::string("agent.") + key, "is required");
  completeAgent(a, has_range, has_target);
  a.crf.axis = scenario.agent_defaults.crf.axis;
  for (int k = 0; k < scenario.dimension; ++k) {
    if (a.start[k] < scenario.workspace_min[k] || a.start[k] > scenario.workspace_max[k])
      throw ScenarioError(source, Reader::line(node["start"]), "agent.start", showVec(a.start, scenario.dimension),
                          "outside the workspace");
    if (a.goal[k] < scenario.workspace_min[k] || a.goal[k] > scenario.workspace_max[k])
      throw ScenarioError(source, Reader::line(node["goal"]), "agent.goal", showVec(a.goal, scenario.dimension),
                          "outside the workspace");
  }
  for (std::size_t o = 0; o < scenario.obstacles.size(); ++o)
    if (a.purpose.kind != PurposeKind::Constant && ballHitsObstacle(scenario.obstacles[o], a.goal, a.radius))
      throw ScenarioError(source, Reader::line(node["goal"]), "agent.goal", showVec(a.goal, scenario.dimension),
                          "the goal is inside obstacles[" + std::to_string(o) + "]");
  return a;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path, 0, "(file)", "", "cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  return parseScenario(text.str(), path);
}

}  // namespace swirl
