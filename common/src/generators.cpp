#include "swirl/generators.hpp"

#include "swirl/dynamics.hpp"
#include "swirl/geometry.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>

namespace swirl {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Agent {
  int id;
  Vec3 start;
  Vec3 goal;
  Vec3 velocity = Vec3::Zero();  ///< non-zero: a constant PRF with a finish line (lanes)
};

struct Scene {
  std::string comment;
  Vec3 min, max;
  std::vector<Obstacle> obstacles;
  std::vector<Agent> agents;
  std::string prf;  ///< "attractor", "harmonic" or "constant"
  double duration = 60.0;
  double dt = 0.01;
  double deadlock_window = 0.0;  ///< > 0: longer than the default, for scenes whose paths lead away from the goal
};

double round6(double v) { return std::round(v * 1e6) / 1e6; }

void emitPoint(YAML::Emitter& out, const Vec3& p, int dim = 2) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < dim; ++k) out << round6(p[k]);
  out << YAML::EndSeq;
}

std::string emit(const GeneratorOptions& o, const Scene& scene) {
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << YAML::Comment(scene.comment) << YAML::Newline;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value
      << (o.name.empty() ? o.kind + "-" + std::to_string(o.agents) + "-seed" + std::to_string(o.seed) : o.name);
  out << YAML::Key << "dimension" << YAML::Value << 2;
  out << YAML::Key << "workspace" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "min"
      << YAML::Value;
  emitPoint(out, scene.min);
  out << YAML::Key << "max" << YAML::Value;
  emitPoint(out, scene.max);
  out << YAML::EndMap;
  out << YAML::Key << "run" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "dt" << YAML::Value
      << scene.dt << YAML::Key << "duration" << YAML::Value << scene.duration;
  if (scene.deadlock_window > 0.0) out << YAML::Key << "deadlock_window" << YAML::Value << scene.deadlock_window;
  out << YAML::EndMap;
  out << YAML::Key << "agent_defaults" << YAML::Value << YAML::BeginMap;
  if (o.shape == "capsule") {  // caps of aspect * radius on a segment: radius from the centre to either end
    out << YAML::Key << "shape" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "type" << YAML::Value
        << "capsule" << YAML::Key << "radius" << YAML::Value << o.aspect * o.radius << YAML::Key << "length"
        << YAML::Value << 2.0 * o.radius * (1.0 - o.aspect) << YAML::EndMap;
  } else if (o.shape == "box") {  // a half-diagonal of radius
    const double corner = std::atan(o.aspect);
    out << YAML::Key << "shape" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "type" << YAML::Value
        << "box" << YAML::Key << "length" << YAML::Value << 2.0 * o.radius * std::cos(corner) << YAML::Key << "width"
        << YAML::Value << 2.0 * o.radius * std::sin(corner) << YAML::EndMap;
  } else {
    out << YAML::Key << "radius" << YAML::Value << o.radius;
  }
  out << YAML::Key << "delta" << YAML::Value << o.delta;
  if (scene.prf == "harmonic")
    out << YAML::Key << "prf" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "kind" << YAML::Value
        << "harmonic" << YAML::Key << "cell" << YAML::Value << std::min(0.25, o.radius / 2.0) << YAML::EndMap;
  if (o.model != "single_integrator") {
    out << YAML::Key << "dynamics" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "model"
        << YAML::Value << o.model;
    const auto limit = [&](const char* key, double v) {
      if (v > 0.0) out << YAML::Key << key << YAML::Value << v;
    };
    limit("max_acceleration", o.max_acceleration);
    if (o.model == "unicycle") {
      limit("max_turn_rate", o.max_turn_rate);
      limit("max_angular_acceleration", o.max_angular_acceleration);
      out << YAML::Key << "reverse" << YAML::Value << o.reverse;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  if (!scene.obstacles.empty()) {
    out << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
    for (const Obstacle& ob : scene.obstacles) {
      out << YAML::Flow << YAML::BeginMap;
      if (const auto* s = std::get_if<Sphere>(&ob)) {
        out << YAML::Key << "type" << YAML::Value << "circle" << YAML::Key << "center" << YAML::Value;
        emitPoint(out, s->center);
        out << YAML::Key << "radius" << YAML::Value << round6(s->radius);
      } else if (const auto* b = std::get_if<Box>(&ob)) {
        out << YAML::Key << "type" << YAML::Value << "box" << YAML::Key << "min" << YAML::Value;
        emitPoint(out, b->min);
        out << YAML::Key << "max" << YAML::Value;
        emitPoint(out, b->max);
      } else if (const auto* h = std::get_if<HalfSpace>(&ob)) {
        out << YAML::Key << "type" << YAML::Value << "wall" << YAML::Key << "point" << YAML::Value;
        emitPoint(out, h->point);
        out << YAML::Key << "normal" << YAML::Value;
        emitPoint(out, h->normal);
      }
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::Key << "agents" << YAML::Value << YAML::BeginSeq;
  for (const Agent& a : scene.agents) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << a.id << YAML::Key << "start"
        << YAML::Value;
    emitPoint(out, a.start);
    out << YAML::Key << "goal" << YAML::Value;
    emitPoint(out, a.goal);
    if (a.velocity != Vec3::Zero()) {
      out << YAML::Key << "prf" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "kind"
          << YAML::Value << "constant" << YAML::Key << "velocity" << YAML::Value;
      emitPoint(out, a.velocity);
      out << YAML::EndMap;
    }
    const Vec3 toward = a.velocity != Vec3::Zero() ? a.velocity : Vec3(a.goal - a.start);
    if (o.model == "unicycle")  // facing its goal (or its flow)
      out << YAML::Key << "dynamics" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "heading"
          << YAML::Value << round6(std::atan2(toward.y(), toward.x())) << YAML::EndMap;
    if (o.shape != "disc" && o.model != "unicycle")  // lying along its way (a unicycle's turns with it)
      out << YAML::Key << "shape" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "heading"
          << YAML::Value << round6(std::atan2(toward.y(), toward.x())) << YAML::EndMap;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

/// Points of a lattice of `spacing` filling [lo, hi] (2-D), shuffled by `rng`.
std::vector<Vec3> lattice(const Vec3& lo, const Vec3& hi, double spacing, std::mt19937& rng) {
  std::vector<Vec3> points;
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += spacing)
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += spacing) points.emplace_back(x, y, 0.0);
  std::shuffle(points.begin(), points.end(), rng);
  return points;
}

struct Sizes {
  double expanded;  ///< rho' = radius + delta (the sensing range defaults to delta) [m]
  double spacing;   ///< lattice spacing of starts and goals: wider than 2 rho' [m]
  double passage;   ///< corridor, door and maze-cell width [m]
};

Sizes sizesOf(const GeneratorOptions& o) {
  const double e = o.radius + o.delta;
  return {e, 2.2 * e, o.passage_scale * 4.0 * e};
}

Scene circle(const GeneratorOptions& o, std::mt19937& rng) {
  const Sizes z = sizesOf(o);
  const int n = o.agents;
  const double r = std::max(3.0 * z.expanded, n * z.spacing / (2.0 * kPi));
  const double turn = std::uniform_real_distribution<double>(0.0, 2.0 * kPi / n)(rng);
  Scene s;
  s.comment = "The antipodal circle: " + std::to_string(n) + " discs on a circle of radius " +
              std::to_string(round6(r)) + " m, each bound for the opposite point.";
  s.prf = "attractor";
  const double half = r + 2.0 * z.expanded + 1.0;
  s.min = Vec3(-half, -half, 0);
  s.max = Vec3(half, half, 0);
  for (int k = 0; k < n; ++k) {
    const double a = turn + 2.0 * kPi * k / n;
    const Vec3 p(r * std::cos(a), r * std::sin(a), 0.0);
    s.agents.push_back({k + 1, p, -p});
  }
  s.duration = 20.0 + 4.0 * r / 0.4;
  return s;
}

Scene swaps(const GeneratorOptions& o, std::mt19937& rng) {
  const Sizes z = sizesOf(o);
  const int n = o.agents;
  const double spacing = 1.3 * 2.0 * z.expanded;  // with a jitter of 10 % of it, still wider than 2 rho'
  const double side = std::ceil(std::sqrt(2.0 * n)) * spacing;
  Scene s;
  s.comment = "Random swaps: " + std::to_string(n) + " discs at random free places; pairs trade places.";
  s.prf = "attractor";
  s.min = Vec3(-side / 2 - 2 * z.expanded, -side / 2 - 2 * z.expanded, 0);
  s.max = -s.min;
  std::vector<Vec3> points = lattice(Vec3(-side / 2, -side / 2, 0), Vec3(side / 2, side / 2, 0), spacing, rng);
  std::uniform_real_distribution<double> jitter(-0.05 * spacing, 0.05 * spacing);
  for (Vec3& p : points) p += Vec3(jitter(rng), jitter(rng), 0.0);
  for (int k = 0; k + 1 < n; k += 2) {
    s.agents.push_back({k + 1, points[k], points[k + 1]});
    s.agents.push_back({k + 2, points[k + 1], points[k]});
  }
  if (n % 2) s.agents.push_back({n, points[n - 1], points[n]});  // the odd one goes to a free place
  s.duration = 30.0 + 3.0 * side;
  return s;
}

Scene crossing(const GeneratorOptions& o, std::mt19937& rng) {
  const Sizes z = sizesOf(o);
  const int east = (o.agents + 1) / 2, north = o.agents - east;
  const int rows = std::min(east, 6), cols = (east + rows - 1) / rows;
  const double height = (rows - 1) * z.spacing;
  const double half = height / 2 + 4 * z.expanded + cols * z.spacing;
  Scene s;
  s.comment = "Crossing flows: " + std::to_string(east) + " discs bound east cross " + std::to_string(north) +
              " bound north.";
  s.prf = "attractor";
  s.min = Vec3(-half - z.expanded, -half - z.expanded, 0);
  s.max = -s.min;
  std::uniform_real_distribution<double> jitter(-0.04 * z.spacing, 0.04 * z.spacing);
  int id = 1;
  for (int k = 0; k < o.agents; ++k) {
    const bool eastward = k < east;
    const int m = eastward ? k : k - east;
    const double across = -height / 2 + (m % rows) * z.spacing + jitter(rng);
    const double along = -half + z.expanded + (m / rows) * z.spacing;
    const Vec3 start = eastward ? Vec3(along, across, 0) : Vec3(across, along, 0);
    const Vec3 goal = eastward ? Vec3(-along, across, 0) : Vec3(across, -along, 0);
    s.agents.push_back({id++, start, goal});
  }
  s.duration = 30.0 + 4.0 * half;
  return s;
}

Scene lanes(const GeneratorOptions& o, std::mt19937&) {
  const Sizes z = sizesOf(o);
  const double width = std::max(z.passage, 4.4 * o.radius);  // two rows of discs side by side
  const int right = (o.agents + 1) / 2, left = o.agents - right;
  const int cols = (std::max(right, left) + 1) / 2;
  const double gap = 2.0 * z.expanded, finish = gap + cols * z.spacing + 2.0 * z.expanded;
  Scene s;
  s.comment = "Lanes: two groups pass each other on a road " + std::to_string(round6(width)) +
              " m wide between walls (Case 5 of the paper, generalised).";
  s.prf = "constant";
  s.min = Vec3(-finish - 2.0 * z.expanded, -width / 2, 0);
  s.max = -s.min;
  s.obstacles.push_back(HalfSpace{Vec3(0, width / 2, 0), Vec3(0, -1, 0)});
  s.obstacles.push_back(HalfSpace{Vec3(0, -width / 2, 0), Vec3(0, 1, 0)});
  for (int k = 0; k < o.agents; ++k) {
    const bool east = k < right;
    const int m = east ? k : k - right;
    const double y = (m % 2 ? -1.0 : 1.0) * width / 4.0;
    const double x = gap + (m / 2) * z.spacing;
    s.agents.push_back({k + 1, Vec3(east ? -x : x, y, 0), Vec3(east ? finish : -finish, 0, 0),
                        Vec3(east ? 1.0 : -1.0, 0, 0)});
  }
  s.duration = 20.0 + 4.0 * finish;
  s.dt = std::min(0.01, o.delta / 20.0);
  return s;
}

/// Starts of one group and goals of the other in room `a`, and the reverse in room `b` (boxes given as lo, hi).
void swapBetween(const GeneratorOptions& o, const Sizes& z, const Vec3& a_lo, const Vec3& a_hi, const Vec3& b_lo,
                 const Vec3& b_hi, std::mt19937& rng, Scene& s) {
  const Vec3 margin(1.1 * z.expanded, 1.1 * z.expanded, 0);  // T_i (radius rho') clear of the walls
  auto free = [&](std::vector<Vec3> points) {
    points.erase(std::remove_if(points.begin(), points.end(),
                                [&](const Vec3& p) {
                                  for (const Obstacle& ob : s.obstacles)
                                    if (ballHitsObstacle(ob, p, margin.x())) return true;
                                  return false;
                                }),
                 points.end());
    return points;
  };
  std::vector<Vec3> in_a = free(lattice(a_lo + margin, a_hi - margin, z.spacing, rng));
  std::vector<Vec3> in_b = free(lattice(b_lo + margin, b_hi - margin, z.spacing, rng));
  const int forth = (o.agents + 1) / 2, back = o.agents - forth;
  if (static_cast<int>(in_a.size()) < o.agents || static_cast<int>(in_b.size()) < o.agents)
    throw GeneratorError("agents: " + std::to_string(o.agents) +
                         " do not fit where this scene starts them; use more --cells or a larger --passage-scale");
  for (int k = 0; k < forth; ++k) s.agents.push_back({k + 1, in_a[k], in_b[back + k]});
  for (int k = 0; k < back; ++k) s.agents.push_back({forth + k + 1, in_b[k], in_a[forth + k]});
}

Scene corridor(const GeneratorOptions& o, std::mt19937& rng) {
  const Sizes z = sizesOf(o);
  const double side = std::ceil(std::sqrt(1.5 * o.agents)) * z.spacing + 2.0 * z.expanded;
  const double half_height = std::max(side, z.passage + 2.0 * z.spacing) / 2.0;
  const double half_length = std::max(2.0 * z.expanded, side / 3.0);
  Scene s;
  s.comment = "The corridor: two rooms joined by a corridor " + std::to_string(round6(z.passage)) +
              " m wide; the groups trade rooms.";
  s.prf = "harmonic";
  s.min = Vec3(-half_length - side, -half_height, 0);
  s.max = -s.min;
  s.obstacles.push_back(Box{Vec3(-half_length, z.passage / 2, -1), Vec3(half_length, half_height + 1, 1)});
  s.obstacles.push_back(Box{Vec3(-half_length, -half_height - 1, -1), Vec3(half_length, -z.passage / 2, 1)});
  swapBetween(o, z, Vec3(s.min.x(), -half_height, 0), Vec3(-half_length, half_height, 0), Vec3(half_length, -half_height, 0),
              Vec3(s.max.x(), half_height, 0), rng, s);
  s.duration = 60.0 + 6.0 * side;
  return s;
}

Scene rooms(const GeneratorOptions& o, std::mt19937& rng) {
  const Sizes z = sizesOf(o);
  const int k = std::max(2, o.cells);
  const double wall = std::max(0.5, o.radius);
  const double room =
      std::max(std::ceil(std::sqrt(1.3 * o.agents)) * z.spacing + 2.0 * z.expanded, z.passage + 2.0 * z.spacing);
  const double pitch = room + wall;
  Scene s;
  s.comment = "Rooms with doors: " + std::to_string(k) + " x " + std::to_string(k) + " rooms, doors " +
              std::to_string(round6(z.passage)) + " m wide; the groups in opposite corner rooms trade places.";
  s.prf = "harmonic";
  s.min = Vec3(0, 0, 0);
  s.max = Vec3(k * pitch - wall, k * pitch - wall, 0);
  for (int line = 1; line < k; ++line) {
    const double at = line * pitch - wall;  // the wall spans [at, at + wall]
    for (int seg = 0; seg < k; ++seg) {
      const double lo = seg * pitch - (seg ? wall : 1.0), hi = seg * pitch + room + (seg + 1 < k ? 0.0 : 1.0);
      const double mid = seg * pitch + room / 2.0, d = z.passage / 2.0;
      // A vertical wall at x = at with a door in the middle of each room's side, and the horizontal one likewise.
      s.obstacles.push_back(Box{Vec3(at, lo, -1), Vec3(at + wall, mid - d, 1)});
      s.obstacles.push_back(Box{Vec3(at, mid + d, -1), Vec3(at + wall, hi, 1)});
      s.obstacles.push_back(Box{Vec3(lo, at, -1), Vec3(mid - d, at + wall, 1)});
      s.obstacles.push_back(Box{Vec3(mid + d, at, -1), Vec3(hi, at + wall, 1)});
    }
  }
  swapBetween(o, z, Vec3(0, 0, 0), Vec3(room, room, 0), Vec3(s.max.x() - room, s.max.y() - room, 0),
              Vec3(s.max.x(), s.max.y(), 0), rng, s);
  s.duration = 60.0 + 10.0 * k * pitch;
  s.deadlock_window = 60.0;  // the way to a door can lead away from the goal
  return s;
}

Scene maze(const GeneratorOptions& o, std::mt19937& rng) {
  const Sizes z = sizesOf(o);
  const int m = std::max(2, o.cells);
  const double wall = std::max(0.5, o.radius);
  const double cell = std::max(z.passage, 1.05 * z.spacing);
  const double pitch = cell + wall;
  // A perfect maze by depth-first search: open[x][y] bit 0 = passage east, bit 1 = passage north.
  std::vector<std::vector<int>> open(m, std::vector<int>(m, 0));
  std::vector<std::vector<bool>> seen(m, std::vector<bool>(m, false));
  std::vector<std::pair<int, int>> stack{{0, 0}};
  seen[0][0] = true;
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    std::vector<std::pair<int, int>> next;
    for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nx = x + dx, ny = y + dy;
      if (nx >= 0 && ny >= 0 && nx < m && ny < m && !seen[nx][ny]) next.push_back({nx, ny});
    }
    if (next.empty()) {
      stack.pop_back();
      continue;
    }
    const auto [nx, ny] = next[std::uniform_int_distribution<std::size_t>(0, next.size() - 1)(rng)];
    if (nx != x) open[std::min(x, nx)][y] |= 1;
    else open[x][std::min(y, ny)] |= 2;
    seen[nx][ny] = true;
    stack.push_back({nx, ny});
  }
  Scene s;
  s.comment = "A maze of " + std::to_string(m) + " x " + std::to_string(m) + " cells " + std::to_string(round6(cell)) +
              " m wide; the groups in opposite corner cells trade places.";
  s.prf = "harmonic";
  s.min = Vec3(0, 0, 0);
  s.max = Vec3(m * pitch - wall, m * pitch - wall, 0);
  for (int x = 0; x < m; ++x)
    for (int y = 0; y < m; ++y) {
      const double x0 = x * pitch, y0 = y * pitch;
      if (x + 1 < m && !(open[x][y] & 1))  // wall east of the cell, posts included
        s.obstacles.push_back(Box{Vec3(x0 + cell, y0 - wall, -1), Vec3(x0 + pitch, y0 + pitch, 1)});
      if (y + 1 < m && !(open[x][y] & 2))  // wall north of the cell
        s.obstacles.push_back(Box{Vec3(x0 - wall, y0 + cell, -1), Vec3(x0 + pitch, y0 + pitch, 1)});
    }
  // One group starts in the bottom row of cells, the other in the top row.
  swapBetween(o, z, Vec3(0, 0, 0), Vec3(s.max.x(), cell, 0), Vec3(0, s.max.y() - cell, 0),
              Vec3(s.max.x(), s.max.y(), 0), rng, s);
  s.duration = 60.0 + 10.0 * m * pitch;
  s.deadlock_window = 60.0;  // the way out of a maze leads away from the goal for a while
  return s;
}

}  // namespace

const std::vector<std::string>& generatorKinds() {
  static const std::vector<std::string> kinds{"circle", "swaps", "crossing", "corridor", "lanes", "maze", "rooms"};
  return kinds;
}

std::string generatorHelp() {
  return "  circle    discs on a circle, each bound for the antipodal point (attractor PRF)\n"
         "  swaps     discs at random places; pairs trade places (attractor PRF)\n"
         "  crossing  two flows crossing at right angles (attractor PRF)\n"
         "  corridor  two rooms joined by a corridor; the groups trade rooms (harmonic PRF)\n"
         "  lanes     two groups pass on a walled road (constant PRF, finish lines; Case 5)\n"
         "  maze      a random perfect maze; groups in opposite corners trade places (harmonic PRF)\n"
         "  rooms     a grid of rooms with doors; groups in opposite corner rooms trade places (harmonic PRF)\n";
}

const std::vector<std::string>& motionModels() {
  static const std::vector<std::string> models{modelName(DynamicsKind::SingleIntegrator),
                                               modelName(DynamicsKind::Unicycle),
                                               modelName(DynamicsKind::DoubleIntegrator)};
  return models;
}

const std::vector<std::string>& bodyShapes() {
  static const std::vector<std::string> shapes{"disc", "capsule", "box"};
  return shapes;
}

std::string generateScenario(const GeneratorOptions& o) {
  const auto& shapes = bodyShapes();
  if (std::find(shapes.begin(), shapes.end(), o.shape) == shapes.end())
    throw GeneratorError("shape: unknown body shape '" + o.shape + "'; one of disc, capsule, box");
  if (!(o.aspect > 0.0 && o.aspect < 1.0)) throw GeneratorError("aspect: must be in (0, 1) (got " + std::to_string(o.aspect) + ")");
  const auto& models = motionModels();
  if (std::find(models.begin(), models.end(), o.model) == models.end())
    throw GeneratorError("model: unknown motion model '" + o.model +
                         "'; one of single_integrator, unicycle, double_integrator");
  if (o.model != "unicycle" && (o.max_turn_rate > 0.0 || o.max_angular_acceleration > 0.0 || o.reverse))
    throw GeneratorError(std::string(o.max_turn_rate > 0.0 ? "max-turn-rate"
                                     : o.reverse           ? "reverse"
                                                           : "max-angular-acceleration") +
                         ": the " + o.model + " model has no turn rate; only unicycles do");
  if (o.model == "single_integrator" && o.max_acceleration > 0.0)
    throw GeneratorError("max-acceleration: the single_integrator model has no acceleration limit; give --model");
  const auto& kinds = generatorKinds();
  if (std::find(kinds.begin(), kinds.end(), o.kind) == kinds.end())
    throw GeneratorError("kind: unknown scene '" + o.kind + "'; one of circle, swaps, crossing, corridor, lanes, maze, rooms");
  if (o.agents < 1 || o.agents > 100000) throw GeneratorError("agents: must be in [1, 100000] (got " + std::to_string(o.agents) + ")");
  if (!(o.radius > 0.0) || !std::isfinite(o.radius)) throw GeneratorError("radius: must be > 0 (got " + std::to_string(o.radius) + ")");
  if (!(o.delta > 0.0) || !std::isfinite(o.delta)) throw GeneratorError("delta: must be > 0 (got " + std::to_string(o.delta) + ")");
  if (!(o.passage_scale > 0.0) || !std::isfinite(o.passage_scale))
    throw GeneratorError("passage-scale: must be > 0 (got " + std::to_string(o.passage_scale) + ")");
  if (o.cells < 2 || o.cells > 64) throw GeneratorError("cells: must be in [2, 64] (got " + std::to_string(o.cells) + ")");
  std::mt19937 rng(o.seed);
  static const std::map<std::string, std::function<Scene(const GeneratorOptions&, std::mt19937&)>> make{
      {"circle", circle}, {"swaps", swaps}, {"crossing", crossing}, {"corridor", corridor},
      {"lanes", lanes},   {"maze", maze},   {"rooms", rooms}};
  if (o.dt < 0.0 || !std::isfinite(o.dt)) throw GeneratorError("dt: must be > 0 (got " + std::to_string(o.dt) + ")");
  Scene scene = make.at(o.kind)(o, rng);
  if (o.dt > 0.0) scene.dt = o.dt;
  return emit(o, scene);
}

}  // namespace swirl
