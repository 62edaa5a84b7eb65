#include "swirl/scenario.hpp"

#include "swirl/dynamics.hpp"

#include "scenario_reader.hpp"

#include "swirl/stillness.hpp"
#include "swirl/validation.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>

namespace swirl {

using detail::Reader;
using detail::showNumber;
using detail::show;
using detail::showVec;

ScenarioError::ScenarioError(std::string file, int line, std::string field, std::string value,
                             const std::string& message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + field + ": " + message +
                         (value.empty() ? std::string() : " (got " + value + ")")),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      value_(std::move(value)) {}

AgentParams defaultAgentParams() { return AgentParams{}; }

namespace {


const std::initializer_list<const char*> kAgentKeys = {
    "id",    "radius", "delta",       "beta",      "sensing_range", "target_radius", "start", "goal", "profile",
    "contact_weight", "crf", "prf", "guard", "cooperative", "circulation", "max_speed", "safety", "dynamics", "shape"};

/// The `dynamics` mapping on top of `d`. A `model` starts from that model's defaults; every other key must be one
/// the model has (a double integrator has no turn rate).
void readDynamics(const Reader& r, const YAML::Node& node, const std::string& field, DynamicsParams& d) {
  if (!node.IsMap()) r.fail(node, field, "must be a mapping");
  const auto f = [&](const char* key) { return Reader::join(field, key); };
  if (node["model"]) {
    const std::string m =
        r.word(node["model"], f("model"), {"single_integrator", "unicycle", "double_integrator"});
    d = DynamicsParams{};
    modelNamed(m, d.kind);
  }
  const char* model = modelName(d.kind);
  for (const char* key : {"max_acceleration", "max_turn_rate", "max_angular_acceleration", "reverse", "heading"}) {
    const bool has = d.kind == DynamicsKind::Unicycle ||
                     (d.kind == DynamicsKind::DoubleIntegrator && std::string(key) == "max_acceleration");
    if (node[key] && !has) r.fail(node[key], f(key), std::string("the ") + model + " model has no " + key);
  }
  r.requireMap(node, field,
               {"model", "max_acceleration", "max_turn_rate", "max_angular_acceleration", "reverse", "heading"});
  if (node["max_acceleration"]) d.max_acceleration = r.limit(node["max_acceleration"], f("max_acceleration"));
  if (node["max_turn_rate"]) d.max_turn_rate = r.limit(node["max_turn_rate"], f("max_turn_rate"));
  if (node["max_angular_acceleration"])
    d.max_angular_acceleration = r.limit(node["max_angular_acceleration"], f("max_angular_acceleration"));
  if (node["reverse"]) d.reverse = r.boolean(node["reverse"], f("reverse"));
  if (node["heading"]) d.heading = r.number(node["heading"], f("heading"));
}

/// The `shape` mapping on top of `shape`. A `type` starts from nothing; every other key must be one that shape has
/// (a box has no radius), and a new capsule or box must give its sizes.
void readShape(const Reader& r, const YAML::Node& node, const std::string& field, ShapeParams& shape) {
  if (!node.IsMap()) r.fail(node, field, "must be a mapping");
  const auto f = [&](const char* key) { return Reader::join(field, key); };
  if (node["type"]) {
    const std::string t = r.word(node["type"], f("type"), {"disc", "sphere", "capsule", "box"});
    shape = ShapeParams{};
    shape.kind = t == "capsule" ? ShapeKind::Capsule : t == "box" ? ShapeKind::Box : ShapeKind::Disc;
    if (shape.kind != ShapeKind::Disc && r.dimension() != 2)
      r.fail(node["type"], f("type"), "a " + t + " is 2-D only; a 3-D agent is a sphere");
    const std::array<const char*, 2> sizes = shape.kind == ShapeKind::Capsule ? std::array<const char*, 2>{"radius", "length"}
                                                                             : std::array<const char*, 2>{"length", "width"};
    if (shape.kind != ShapeKind::Disc)
      for (const char* key : sizes)
        if (!node[key]) r.fail(node, f(key), "is required for a " + t);
  }
  const char* name = shape.kind == ShapeKind::Capsule ? "capsule" : shape.kind == ShapeKind::Box ? "box" : "disc";
  for (const char* key : {"radius", "length", "width", "heading"}) {
    const std::string k = key;
    const bool has = (shape.kind == ShapeKind::Capsule && k != "width") || (shape.kind == ShapeKind::Box && k != "radius");
    if (node[key] && !has)
      r.fail(node[key], f(key),
             std::string("a ") + name + " has no " + key +
                 (shape.kind == ShapeKind::Disc ? " (a disc's size is the agent's radius)" : ""));
  }
  r.requireMap(node, field, {"type", "radius", "length", "width", "heading"});
  if (node["radius"]) shape.radius = r.positive(node["radius"], f("radius"));
  if (node["length"]) shape.length = r.positive(node["length"], f("length"));
  if (node["width"]) shape.width = r.positive(node["width"], f("width"));
  if (node["heading"]) shape.heading = r.number(node["heading"], f("heading"));
}

/// Whose keys a mapping holds: one agent's (with id, start and goal) or agent_defaults'.
enum class KeysOf { Agent, Defaults };

/// Applies the agent keys present in `node` on top of `a`, and notes in `given` the defaulted keys it gives.
void readAgentKeys(const Reader& r, const YAML::Node& node, const std::string& field, AgentParams& a, KeysOf whose,
                   GivenKeys& given) {
  if (whose == KeysOf::Agent) {
    r.requireMap(node, field, kAgentKeys);
  } else {
    r.requireMap(node, field,
                 {"radius", "delta", "beta", "sensing_range", "target_radius", "profile", "contact_weight", "crf",
                  "prf", "guard", "cooperative", "circulation", "max_speed", "safety", "dynamics", "shape"});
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
    given.sensing_range = true;
  }
  if (node["target_radius"]) {
    a.target_radius = r.positive(node["target_radius"], f("target_radius"));
    given.target_radius = true;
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
  if (const YAML::Node dynamics = node["dynamics"]) readDynamics(r, dynamics, f("dynamics"), a.dynamics);
  if (const YAML::Node shape = node["shape"]) readShape(r, shape, f("shape"), a.shape);
  if (a.shape.kind != ShapeKind::Disc) {
    if (node["radius"])
      r.fail(node["radius"], f("radius"),
             "is the bounding radius of a capsule or box, made from its shape's sizes; give those in shape");
  }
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
/// The workspace box (in 2-D, in the z = 0 plane).
void readWorkspace(const Reader& r, const YAML::Node& root, Scenario& s) {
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
}

/// The common circulation sense (eq. 16): +z in 2-D; a unit axis of the file's choice in 3-D.
Vec3 readCirculationAxis(const Reader& r, const YAML::Node& root, int dimension) {
  Vec3 axis = Vec3::UnitZ();
  if (const YAML::Node ax = root["circulation_axis"]) {
    if (dimension == 2) r.fail(ax, "circulation_axis", "is 3-D only: in 2-D circulation is always +90 degrees");
    axis = r.vec3(ax, "circulation_axis");
    if (axis.norm() < 1e-12) r.fail(ax, "circulation_axis", "must not be zero");
    axis.normalize();
  }
  return axis;
}

/// The run mapping: step, duration, integrator, the detector's settings and what is recorded.
void readRun(const Reader& r, const YAML::Node& run, RunSettings& settings) {
  r.requireMap(run, "run", {"dt", "duration", "integrator", "arrival_tolerance", "deadlock_window",
                            "deadlock_min_progress", "curvature_min_speed", "record"});
  if (run["dt"]) settings.dt = r.positive(run["dt"], "run.dt");
  if (run["duration"]) settings.duration = r.positive(run["duration"], "run.duration");
  if (run["integrator"])
    settings.integrator =
        r.word(run["integrator"], "run.integrator", {"euler", "rk4"}) == "euler" ? Integrator::Euler : Integrator::RK4;
  if (run["arrival_tolerance"])
    settings.arrival_tolerance = r.positive(run["arrival_tolerance"], "run.arrival_tolerance");
  if (run["deadlock_window"]) settings.deadlock_window = r.positive(run["deadlock_window"], "run.deadlock_window");
  if (run["deadlock_min_progress"])
    settings.deadlock_min_progress = r.positive(run["deadlock_min_progress"], "run.deadlock_min_progress");
  if (run["curvature_min_speed"])
    settings.curvature_min_speed = r.nonNegative(run["curvature_min_speed"], "run.curvature_min_speed");
  if (const YAML::Node record = run["record"]) {
    r.requireMap(record, "run.record", {"every", "trajectories"});
    if (record["every"]) {
      const int every = r.integer(record["every"], "run.record.every");
      if (every < 1) r.fail(record["every"], "run.record.every", "must be at least 1 (a row every this many steps)");
      settings.record.every = every;
    }
    if (record["trajectories"])
      settings.record.trajectories = r.boolean(record["trajectories"], "run.record.trajectories");
  }
  if (settings.dt > settings.duration) r.fail(run["dt"], "run.dt", "must not exceed run.duration");
  // A stall is a window without progress; a verdict needs the window to outlast the time a body takes to count
  // as still (stillness.hpp) and to hold more than one step.
  if (run["deadlock_window"] &&
      (settings.deadlock_window <= kStillAfter || settings.deadlock_window < 2.0 * settings.dt))
    r.fail(run["deadlock_window"], "run.deadlock_window",
           "must be longer than " + std::to_string(static_cast<int>(kStillAfter)) +
               " s (the time a body takes to count as still) and at least 2 run.dt");
}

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

  readWorkspace(r, root, s);
  const Vec3 axis = readCirculationAxis(r, root, s.dimension);
  if (const YAML::Node run = root["run"]) readRun(r, run, s.run);

  AgentParams defaults = defaultAgentParams();
  GivenKeys defaults_given;
  if (const YAML::Node d = root["agent_defaults"])
    readAgentKeys(r, d, "agent_defaults", defaults, KeysOf::Defaults, defaults_given);

  if (const YAML::Node obs = root["obstacles"]) {
    if (!obs.IsSequence()) r.fail(obs, "obstacles", "must be a list");
    for (std::size_t i = 0; i < obs.size(); ++i) s.obstacles.push_back(readObstacle(r, obs[i], "obstacles[" + std::to_string(i) + "]"));
  }

  defaults.crf.axis = axis;
  s.agent_defaults = defaults;
  s.defaults_given = defaults_given;

  const YAML::Node agents = root["agents"];
  if (!agents || !agents.IsSequence() || agents.size() == 0) r.fail(agents ? agents : root, "agents", "needs at least one agent");
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const std::string field = "agents[" + std::to_string(i) + "]";
    AgentParams a = defaults;
    GivenKeys given = defaults_given;
    readAgentKeys(r, agents[i], field, a, KeysOf::Agent, given);
    for (const char* key : {"id", "start", "goal"})
      if (!agents[i][key]) r.fail(agents[i], field + "." + key, "is required");
    completeAgent(a, given);
    a.crf.axis = axis;
    s.agents.push_back(a);
  }
  detail::validate(r, root, s);
  for (std::string& w : passageWarnings(s)) s.warnings.push_back(std::move(w));
  return s;
}
}  // namespace

bool hasRobots(const Scenario& scenario) {
  return hasInertia(scenario.agent_defaults) ||
         std::any_of(scenario.agents.begin(), scenario.agents.end(), [](const AgentParams& a) { return hasInertia(a); });
}

bool hasShapes(const Scenario& scenario) {
  const auto shaped = [](const AgentParams& a) { return a.shape.kind != ShapeKind::Disc; };
  return shaped(scenario.agent_defaults) || std::any_of(scenario.agents.begin(), scenario.agents.end(), shaped);
}

namespace {
const char* const kWorldMotionSource = " (the scenario's entry for it, or agent_defaults for an agent it does not list)";
}  // namespace

AgentParams worldMotion(const Scenario& scenario, int id) {
  for (const AgentParams& a : scenario.agents)
    if (a.id == id) return a;
  return scenario.agent_defaults;
}

std::string unknownToTheWorld(const Scenario& scenario, const AgentParams& agent) {
  const AgentParams world = worldMotion(scenario, agent.id);
  const DynamicsParams &mine = agent.dynamics, &its = world.dynamics;
  if (mine.kind != its.kind)
    return std::string("its dynamics.model is ") + modelName(mine.kind) + ", but the world moves it as " +
           modelName(its.kind) + kWorldMotionSource;
  const ShapeParams &body = agent.shape, &world_body = world.shape;
  if (body.kind != world_body.kind || body.radius != world_body.radius || body.length != world_body.length ||
      body.width != world_body.width || body.heading != world_body.heading)
    return std::string("its shape differs from the one the world moves it as") + kWorldMotionSource;
  if (hasInertia(agent) && (mine.max_acceleration != its.max_acceleration || mine.max_turn_rate != its.max_turn_rate ||
                            mine.max_angular_acceleration != its.max_angular_acceleration ||
                            mine.reverse != its.reverse || mine.heading != its.heading ||
                            agent.max_speed != world.max_speed))
    return std::string("its dynamics limits or max_speed differ from those the world moves it by") + kWorldMotionSource;
  return "";
}

void completeAgent(AgentParams& a, const GivenKeys& given) {
  a.radius = boundingRadius(a.shape, a.radius);  // rho_i of the ring, the target zone and eq. 23
  if (!given.sensing_range) a.sensing_range = a.weight.delta;        // rho'_i = rho_i + delta_i by default
  if (!given.target_radius) a.target_radius = a.radius + a.sensing_range;  // the smallest T_i eq. 3 allows
  a.weight.cutoff = a.sensing_range;
}

AgentParams agentFromDefaults(const Scenario& scenario, int id, const Vec3& start, const Vec3& goal) {
  AgentParams a = scenario.agent_defaults;
  a.id = id;
  a.start = start;
  a.goal = goal;
  completeAgent(a, scenario.defaults_given);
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
  GivenKeys given = scenario.defaults_given;
  readAgentKeys(r, node, "agent", a, KeysOf::Agent, given);
  for (const char* key : {"id", "start", "goal"})
    if (!node[key]) r.fail(node, std::string("agent.") + key, "is required");
  completeAgent(a, given);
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
