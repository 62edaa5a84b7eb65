// swirl_audit: measures a recorded run again with FCL. Every recorded step of trajectories.csv is laid out as FCL
// geometry (fcl_shapes.hpp: each body's true shape at its recorded pose), and FCL's broadphase and narrowphase say
// which bodies collide with each other or with an obstacle, and how near they came. This is a check independent of
// swirl's own geometry (shape.hpp), which the run measured itself with.
//   swirl_audit [SCENARIO] RUN_DIR [--json FILE]   (SCENARIO: by default the run's own RUN_DIR/scenario.yaml)
// Exit status: 0 when FCL finds no collision, 3 when it finds one, 2 for bad input, 1 for other failures.

#include "swirl/controller.hpp"
#include "swirl/fcl_shapes.hpp"
#include "swirl/scenario.hpp"

#include "swirl/cli.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace swirl {
namespace {

using Object = fcl::CollisionObjectd;
constexpr int kBadRun = 3;

/// What FCL found over the run.
struct Findings {
  long steps = 0;
  long rows = 0;
  long expected_steps = -1;      ///< the steps summary.json says the run made, plus step 0 (-1: no summary)
  long body_collisions = 0;      ///< pair-steps in which two bodies collide
  long obstacle_collisions = 0;  ///< body-obstacle pair-steps in which they collide
  double least_body_distance = std::numeric_limits<double>::infinity();      ///< [m], over the pairs apart
  double least_obstacle_distance = std::numeric_limits<double>::infinity();  ///< [m], over the pairs apart
  std::string first_collision;   ///< where, as "step S: agent A and agent B" (empty when none)
};

/// One agent's FCL object, made once from its scenario entry; the object's user data points back here (an
/// obstacle's has none).
struct Tracked {
  const AgentParams* params = nullptr;
  std::unique_ptr<Object> object;
  long step = -1;  ///< the last step with a row of it
};

/// The columns of trajectories.csv the audit reads.
struct Columns {
  int step = -1, id = -1, x = -1, y = -1, z = -1, theta = -1;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

class Auditor {
 public:
  Auditor(const Scenario& scenario, const std::string& trajectories) : scenario_(scenario), path_(trajectories) {
    for (const AgentParams& p : scenario.agents) {
      FclPlaced placed = fclBody(p.shape, p.radius, p.start, shapeHeading(p, p.dynamics.heading));
      Tracked& t = by_id_[p.id];
      t.params = &p;
      t.object = std::make_unique<Object>(placed.geometry, placed.pose);
      t.object->setUserData(&t);
    }
    std::vector<Object*> raw;
    for (const Obstacle& o : scenario.obstacles) {
      const FclPlaced placed = fclObstacle(o);
      auto object = std::make_unique<Object>(placed.geometry, placed.pose);
      object->setUserData(nullptr);  // FCL leaves it unset: null marks an obstacle
      object->computeAABB();
      // A wall's bounding box is infinite, which FCL's tree cannot hold: walls are measured against every body,
      // FCL's collision with the half-space itself, its distance with a cube far larger than the workspace.
      if (const auto* wall = std::get_if<HalfSpace>(&o)) {
        walls_.push_back(std::move(object));
        const Vec3 centre = 0.5 * (scenario.workspace_min + scenario.workspace_max);
        const double side = 4.0 * (scenario.workspace_max - scenario.workspace_min).norm() + 100.0;
        const FclPlaced slab = fclWallSlab(*wall, centre, side);
        wall_slabs_.push_back(std::make_unique<Object>(slab.geometry, slab.pose));
        wall_slabs_.back()->setUserData(nullptr);
        wall_slabs_.back()->computeAABB();
      } else {
        obstacles_.push_back(std::move(object));
      }
    }
    for (auto& o : obstacles_) raw.push_back(o.get());
    obstacle_tree_.registerObjects(raw);
    obstacle_tree_.setup();
    distance_request_.gjk_solver_type = fcl::GST_INDEP;
    distance_request_.distance_tolerance = 1e-9;
  }

  Findings run() {
    std::ifstream in(path_);
    if (!in) throw std::runtime_error(path_ + ": cannot be read");
    std::string line;
    std::getline(in, line);
    const Columns c = columnsOf(split(line));
    long line_number = 1, current = -1;
    while (std::getline(in, line)) {
      ++line_number;
      if (in.eof()) break;  // a last line without its newline: cut off by a killed run, as the report takes it
      if (line.empty()) continue;
      const std::vector<std::string> cells = split(line);
      const auto cell = [&](int k, const char* name) {
        if (k >= static_cast<int>(cells.size()))
          throw ScenarioError(path_, static_cast<int>(line_number), name, "", "the row has no such cell");
        return cells[static_cast<std::size_t>(k)];
      };
      const auto number = [&](int k, const char* name) {
        const std::string text = cell(k, name);
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && std::isfinite(v)) return v;
        } catch (const std::exception&) {
        }
        throw ScenarioError(path_, static_cast<int>(line_number), name, text, "must be a finite number");
      };
      const long step = static_cast<long>(number(c.step, "step"));
      if (step < current)
        throw ScenarioError(path_, static_cast<int>(line_number), "step", std::to_string(step),
                            "comes after step " + std::to_string(current));
      if (step != current) {
        measureStep(current);
        current = step;
      }
      const int id = static_cast<int>(number(c.id, "id"));
      const auto it = by_id_.find(id);
      if (it == by_id_.end())
        throw ScenarioError(path_, static_cast<int>(line_number), "id", std::to_string(id),
                            "no agent of the scenario has this id");
      if (it->second.step == step)
        throw ScenarioError(path_, static_cast<int>(line_number), "id", std::to_string(id),
                            "a second row of this agent in step " + std::to_string(step));
      it->second.step = step;
      const AgentParams& p = *it->second.params;
      const Vec3 x(number(c.x, "x"), number(c.y, "y"), c.z >= 0 ? number(c.z, "z") : 0.0);
      const double theta = c.theta >= 0 ? number(c.theta, "theta") : p.dynamics.heading;
      Object* o = it->second.object.get();
      o->setTransform(fclBodyPose(p.shape, x, shapeHeading(p, theta)));
      o->computeAABB();
      present_.push_back(o);
      ++findings_.rows;
    }
    measureStep(current);
    return findings_;
  }

 private:
  Columns columnsOf(const std::vector<std::string>& header) const {
    Columns c;
    for (int k = 0; k < static_cast<int>(header.size()); ++k) {
      const std::string& h = header[static_cast<std::size_t>(k)];
      if (h == "step") c.step = k;
      if (h == "id") c.id = k;
      if (h == "x") c.x = k;
      if (h == "y") c.y = k;
      if (h == "z") c.z = k;
      if (h == "theta") c.theta = k;
    }
    for (const auto& [k, name] : {std::pair{c.step, "step"}, {c.id, "id"}, {c.x, "x"}, {c.y, "y"}})
      if (k < 0) throw ScenarioError(path_, 1, name, "", "the header has no such column");
    return c;
  }

  /// The bodies of one step against each other and against the obstacles.
  void measureStep(long step) {
    if (present_.empty()) return;
    ++findings_.steps;
    fcl::DynamicAABBTreeCollisionManagerd bodies;
    bodies.registerObjects(present_);
    bodies.setup();
    step_ = step;
    bodies.collide(this, [](Object* a, Object* b, void* self) {
      static_cast<Auditor*>(self)->collide(a, b);
      return false;
    });
    bodies.distance(this, [](Object* a, Object* b, void* self, double& least) {
      static_cast<Auditor*>(self)->distance(a, b, least);
      return false;
    });
    if (!obstacles_.empty()) {
      bodies.collide(&obstacle_tree_, this, [](Object* a, Object* b, void* self) {
        static_cast<Auditor*>(self)->collide(a, b);
        return false;
      });
      bodies.distance(&obstacle_tree_, this, [](Object* a, Object* b, void* self, double& least) {
        static_cast<Auditor*>(self)->distance(a, b, least);
        return false;
      });
    }
    for (Object* body : present_)
      for (std::size_t w = 0; w < walls_.size(); ++w) {
        collide(body, walls_[w].get());
        double ignored = std::numeric_limits<double>::infinity();
        distance(body, wall_slabs_[w].get(), ignored, walls_[w].get());
      }
    for (const auto& [a, b] : colliding_) {
      (isBody(a) && isBody(b) ? findings_.body_collisions : findings_.obstacle_collisions) += 1;
      if (findings_.first_collision.empty())
        findings_.first_collision = "step " + std::to_string(step_) + ": " + nameOf(a) + " and " + nameOf(b);
    }
    colliding_.clear();
    present_.clear();
  }

  static const Tracked* bodyOf(const Object* o) { return static_cast<const Tracked*>(o->getUserData()); }
  static bool isBody(const Object* o) { return bodyOf(o) != nullptr; }
  static std::string nameOf(const Object* o) {
    return isBody(o) ? "agent " + std::to_string(bodyOf(o)->params->id) : "an obstacle";
  }

  /// A pair in collision this step, counted once whichever query found it; `a` is the body when one is.
  void markColliding(Object* a, Object* b) {
    if (!isBody(a)) std::swap(a, b);
    if (isBody(b) && bodyOf(b)->params->id < bodyOf(a)->params->id) std::swap(a, b);
    colliding_.insert({a, b});
  }

  void collide(Object* a, Object* b) {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(a, b, request, result);
    if (result.isCollision()) markColliding(a, b);
  }

  /// FCL's distance of a pair apart, kept when it is the least so far; `least` lets FCL's broadphase skip pairs
  /// whose bounding boxes lie further apart. FCL gives -1 for shapes that meet: that pair collides (`as`, when
  /// given, names the obstacle for the collision: a wall's half-space rather than the cube its distance is
  /// measured to).
  void distance(Object* a, Object* b, double& least, Object* as = nullptr) {
    fcl::DistanceResultd result;
    fcl::distance(a, b, distance_request_, result);
    if (result.min_distance < 0.0) {
      markColliding(a, as ? as : b);
      return;
    }
    const bool bodies = isBody(a) && isBody(b);
    double& kept = bodies ? findings_.least_body_distance : findings_.least_obstacle_distance;
    kept = std::min(kept, result.min_distance);
    least = std::min(least, result.min_distance);
  }

  const Scenario& scenario_;
  std::string path_;
  std::map<int, Tracked> by_id_;
  std::vector<std::unique_ptr<Object>> obstacles_, walls_, wall_slabs_;
  fcl::DynamicAABBTreeCollisionManagerd obstacle_tree_;
  fcl::DistanceRequestd distance_request_;
  std::vector<Object*> present_;
  std::set<std::pair<Object*, Object*>> colliding_;  ///< this step's
  long step_ = 0;
  Findings findings_;
};

nlohmann::json toJson(const Findings& f) {
  const auto metres = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"steps", f.steps},
          {"expected_steps", f.expected_steps},
          {"rows", f.rows},
          {"body_collisions", f.body_collisions},
          {"obstacle_collisions", f.obstacle_collisions},
          {"least_body_distance", metres(f.least_body_distance)},
          {"least_obstacle_distance", metres(f.least_obstacle_distance)},
          {"first_collision", f.first_collision}};
}

}  // namespace
}  // namespace swirl

int main(int argc, char** argv) {
  CLI::App app{"swirl_audit: measure a recorded run again with FCL, between the bodies' true shapes"};
  std::vector<std::string> paths;
  std::string json_path;
  app.add_option("paths", paths, "[SCENARIO] RUN_DIR: the run's scenario YAML (default RUN_DIR/scenario.yaml, the "
                                 "run's own copy) and the run directory (its trajectories.csv)")
      ->required()
      ->expected(1, 2);
  app.add_option("--json", json_path, "also write the findings to this file as JSON");
  if (const auto stop = swirl::cli::parse(app, argc, argv)) return *stop;
  const std::string run_dir = paths.back();
  const std::string scenario_path = paths.size() == 2 ? paths.front() : run_dir + "/scenario.yaml";
  for (const std::string& why : {CLI::ExistingFile(scenario_path), CLI::ExistingDirectory(run_dir)})
    if (!why.empty()) {
      std::cerr << "swirl_audit: " << why << "\n";
      return swirl::cli::kBadInput;
    }

  return swirl::cli::exitStatusOf([&] {
    const swirl::Scenario scenario = swirl::loadScenario(scenario_path);
    swirl::Auditor auditor(scenario, run_dir + "/trajectories.csv");
    swirl::Findings f = auditor.run();
    if (f.steps == 0)
      throw swirl::ScenarioError(run_dir + "/trajectories.csv", 1, "rows", "",
                                 "no step to audit (a run recorded with trajectories: false?)");
    if (std::ifstream summary(run_dir + "/summary.json"); summary) {
      const auto j = nlohmann::json::parse(summary, nullptr, false);
      if (j.is_object() && j.contains("steps") && j["steps"].is_number_integer())
        f.expected_steps = j["steps"].get<long>() + 1;
    }
    std::cout << "swirl_audit: " << f.steps << " steps, " << f.rows << " body rows; FCL collisions: "
              << f.body_collisions << " between bodies, " << f.obstacle_collisions
              << " with obstacles; least FCL distance " << f.least_body_distance << " m between bodies, "
              << f.least_obstacle_distance << " m to an obstacle\n";
    if (!f.first_collision.empty()) std::cout << "swirl_audit: the first collision: " << f.first_collision << "\n";
    if (f.expected_steps >= 0 && f.steps != f.expected_steps)
      std::cout << "swirl_audit: warning: the record has " << f.steps << " of the run's " << f.expected_steps
                << " steps (run.record.every > 1?): only those were measured\n";
    if (!json_path.empty()) {
      std::ofstream out(json_path);
      out << swirl::toJson(f).dump(2) << "\n";
      if (!out) throw std::runtime_error(json_path + ": cannot be written");
    }
    return f.body_collisions + f.obstacle_collisions > 0 ? swirl::kBadRun : swirl::cli::kSuccess;
  });
}
