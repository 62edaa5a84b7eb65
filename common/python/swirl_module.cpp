// The Python module `swirl`: a thin binding of the pure core (scenarios, generators, the in-process simulator
// and the controller). The C++ is the single implementation; nothing is re-done here. docs/python.md.

#include "swirl/controller.hpp"
#include "swirl/generators.hpp"
#include "swirl/recorder.hpp"
#include "swirl/scenario.hpp"
#include "swirl/simulator.hpp"
#include "swirl/validation.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>

namespace py = pybind11;
using namespace pybind11::literals;

namespace swirl {
namespace {

/// What a run leaves, as arrays: row k is the state at time[k]; NaN where an agent is not in the workspace.
struct RunResult {
  std::vector<double> time;
  std::vector<int> ids;
  std::vector<double> positions;   ///< steps x agents x 3, row-major
  std::vector<double> velocities;  ///< the same shape: the applied u
  std::vector<std::string> statuses;
  std::vector<double> arrival_times, path_lengths, max_curvatures;
  std::vector<Event> events;  ///< plain C++: they are collected while the GIL is released
  double min_separation = 0.0;
  long overlaps = 0;
  std::string directory;
};

class Collector : public StepObserver {
 public:
  Collector(RunResult& result, StepObserver* also) : r_(result), also_(also) {}
  void onStep(const WorldModel& world, const std::vector<Command>& commands) override {
    if (also_) also_->onStep(world, commands);
    const auto& agents = world.agents();
    if (r_.ids.empty())
      for (const AgentRecord& a : agents) r_.ids.push_back(a.params.id);
    r_.time.push_back(world.time());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t s = 0; s < agents.size(); ++s) {
      const bool here = agents[s].present();
      for (int k = 0; k < 3; ++k) {
        r_.positions.push_back(here ? agents[s].position[k] : nan);
        r_.velocities.push_back(here && s < commands.size() ? commands[s].u[k] : nan);
      }
    }
  }
  void onEvents(const std::vector<Event>& events) override {
    if (also_) also_->onEvents(events);
    r_.events.insert(r_.events.end(), events.begin(), events.end());
  }

 private:
  RunResult& r_;
  StepObserver* also_;
};

RunResult simulate(const Scenario& scenario, const std::optional<std::string>& out,
                   const std::optional<std::string>& integrator) {
  Scenario s = scenario;
  if (integrator) {
    if (*integrator == "euler") s.run.integrator = Integrator::Euler;
    else if (*integrator == "rk4") s.run.integrator = Integrator::RK4;
    else throw py::value_error("integrator: must be 'euler' or 'rk4' (got '" + *integrator + "')");
  }
  RunResult result;
  std::unique_ptr<RunRecorder> recorder;
  if (out) {
    recorder = std::make_unique<RunRecorder>(*out, false, hasRobots(s));
    if (!s.source.empty() && s.source.front() != '(' && s.source.front() != '<') recorder->copyScenario(s.source);
    result.directory = *out;
  }
  Simulator sim(s);
  Collector collector(result, recorder.get());
  {
    py::gil_scoped_release release;  // pure C++ from here on
    sim.run(&collector);
  }
  if (recorder) recorder->writeSummary(sim.world());
  for (const AgentRecord& a : sim.world().agents()) {
    result.statuses.push_back(toString(a.status));
    result.arrival_times.push_back(a.arrival_time);
    result.path_lengths.push_back(a.path_length);
    result.max_curvatures.push_back(a.max_curvature);
  }
  result.min_separation = sim.world().minSeparation();
  result.overlaps = sim.world().overlaps();
  return result;
}

py::array_t<double> cube(const std::vector<double>& data, std::size_t steps, std::size_t agents) {
  py::array_t<double> a({steps, agents, std::size_t{3}});
  std::copy(data.begin(), data.end(), a.mutable_data());
  return a;
}

Sensing sensingOf(const std::vector<std::pair<Vec3, double>>& neighbours,
                  const std::vector<std::pair<Vec3, Vec3>>& boundary) {
  Sensing s;
  for (const auto& [offset, radius] : neighbours) s.neighbours.push_back({offset, radius});
  for (const auto& [offset, normal] : boundary) {
    if (std::abs(normal.norm() - 1.0) > 1e-9) throw py::value_error("boundary: every normal must be a unit vector");
    s.boundary.push_back({offset, normal});
  }
  return s;
}

Vec3 point(const Eigen::VectorXd& v, const char* what) {
  if (v.size() != 2 && v.size() != 3)
    throw py::value_error(std::string(what) + ": needs 2 or 3 components (got " + std::to_string(v.size()) + ")");
  return Vec3(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
}

}  // namespace
}  // namespace swirl

PYBIND11_MODULE(swirl, m) {
  using namespace swirl;
  m.doc() = "swirl: decentralized multi-agent navigation with vector-harmonic potential fields (Masoud). "
            "A thin binding of the C++ core: scenarios, generators, the in-process simulator and the controller.";

  static py::exception<ScenarioError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      PyObject* type = scenario_error.ptr();
      py::object instance = py::reinterpret_steal<py::object>(PyObject_CallFunction(type, "s", e.what()));
      instance.attr("file") = e.file();
      instance.attr("line") = e.line();
      instance.attr("field") = e.field();
      instance.attr("value") = e.value();
      PyErr_SetObject(type, instance.ptr());
    } catch (const GeneratorError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<AgentParams>(m, "Agent", "One agent's parameters (metres, seconds).")
      .def_readwrite("id", &AgentParams::id)
      .def_readwrite("radius", &AgentParams::radius, "rho_i [m]")
      .def_readwrite("sensing_range", &AgentParams::sensing_range, "ring width beyond the body [m]")
      .def_readwrite("target_radius", &AgentParams::target_radius, "T_i's radius [m]")
      .def_property("start", [](const AgentParams& a) { return a.start; },
                    [](AgentParams& a, const Eigen::VectorXd& v) { a.start = point(v, "start"); })
      .def_property("goal", [](const AgentParams& a) { return a.goal; },
                    [](AgentParams& a, const Eigen::VectorXd& v) { a.goal = point(v, "goal"); })
      .def_readwrite("cooperative", &AgentParams::cooperative)
      .def_readwrite("circulation", &AgentParams::circulation)
      .def_readwrite("max_speed", &AgentParams::max_speed, "|u| limit [m/s]")
      .def_readwrite("safety", &AgentParams::safety, "filter u so that no Euler step of dt makes an overlap")
      .def_property_readonly("delta", [](const AgentParams& a) { return a.weight.delta; })
      .def_property_readonly("prf", [](const AgentParams& a) {
        switch (a.purpose.kind) {
          case PurposeKind::Constant: return "constant";
          case PurposeKind::Harmonic: return "harmonic";
          default: return "attractor";
        }
      })
      .def("__repr__", [](const AgentParams& a) {
        return "<swirl.Agent " + std::to_string(a.id) + " radius " + std::to_string(a.radius) + ">";
      });

  py::class_<Scenario>(m, "Scenario", "A loaded, validated scenario (docs/scenarios.md).")
      .def_readonly("name", &Scenario::name)
      .def_readonly("source", &Scenario::source)
      .def_readonly("dimension", &Scenario::dimension)
      .def_readonly("workspace_min", &Scenario::workspace_min)
      .def_readonly("workspace_max", &Scenario::workspace_max)
      .def_readwrite("agents", &Scenario::agents)
      .def_readonly("warnings", &Scenario::warnings)
      .def_property_readonly("obstacle_count", [](const Scenario& s) { return s.obstacles.size(); })
      .def_property("dt", [](const Scenario& s) { return s.run.dt; }, [](Scenario& s, double v) {
        if (!(v > 0.0) || !std::isfinite(v)) throw py::value_error("dt: must be > 0");
        s.run.dt = v;
      })
      .def_property("duration", [](const Scenario& s) { return s.run.duration; }, [](Scenario& s, double v) {
        if (!(v > 0.0) || !std::isfinite(v)) throw py::value_error("duration: must be > 0");
        s.run.duration = v;
      })
      .def("__repr__", [](const Scenario& s) {
        return "<swirl.Scenario '" + s.name + "': " + std::to_string(s.agents.size()) + " agents, " +
               std::to_string(s.obstacles.size()) + " obstacles>";
      });

  m.def("load_scenario", &loadScenario, "path"_a, "Reads and validates a scenario file; raises ScenarioError.");
  m.def("parse_scenario", &parseScenario, "text"_a, "source"_a = "<string>",
        "Parses and validates scenario text; raises ScenarioError naming `source`.");
  m.def("generator_kinds", &generatorKinds, "The scenes generate() makes.");
  m.def(
      "generate",
      [](const std::string& kind, int agents, unsigned seed, double radius, double delta, int cells,
         double passage_scale, const std::string& name) {
        GeneratorOptions o;
        o.kind = kind;
        o.agents = agents;
        o.seed = seed;
        o.radius = radius;
        o.delta = delta;
        o.cells = cells;
        o.passage_scale = passage_scale;
        o.name = name;
        return generateScenario(o);
      },
      "kind"_a, "agents"_a = 8, "seed"_a = 1, "radius"_a = 0.5, "delta"_a = 0.8, "cells"_a = 4,
      "passage_scale"_a = 1.2, "name"_a = "",
      "A seeded, reproducible scene as scenario YAML text (pass it to parse_scenario).");
  m.def("needed_passage_width", &neededPassageWidth, "scenario"_a,
        "Condition 3 of eq. 23: 2 (rho'_1 + rho'_2) of the two largest agents [m].");

  py::class_<RunResult>(m, "Run", "What simulate() returns. Arrays are indexed [step, agent, axis].")
      .def_property_readonly("time", [](const RunResult& r) { return py::array_t<double>(r.time.size(), r.time.data()); })
      .def_property_readonly("ids", [](const RunResult& r) { return py::array_t<int>(r.ids.size(), r.ids.data()); })
      .def_property_readonly("positions", [](const RunResult& r) { return cube(r.positions, r.time.size(), r.ids.size()); })
      .def_property_readonly("velocities", [](const RunResult& r) { return cube(r.velocities, r.time.size(), r.ids.size()); })
      .def_readonly("statuses", &RunResult::statuses)
      .def_property_readonly("arrival_times", [](const RunResult& r) {
        return py::array_t<double>(r.arrival_times.size(), r.arrival_times.data()); })
      .def_property_readonly("path_lengths", [](const RunResult& r) {
        return py::array_t<double>(r.path_lengths.size(), r.path_lengths.data()); })
      .def_property_readonly("max_curvatures", [](const RunResult& r) {
        return py::array_t<double>(r.max_curvatures.size(), r.max_curvatures.data()); })
      .def_property_readonly("events", [](const RunResult& r) {
        py::list out;
        for (const Event& e : r.events) out.append(py::make_tuple(e.time, e.id, toString(e.kind), e.detail));
        return out;
      }, "(time, id, kind, detail) tuples")
      .def_readonly("min_separation", &RunResult::min_separation, "min over pairs and steps of the surface gap [m]")
      .def_readonly("overlaps", &RunResult::overlaps)
      .def_readonly("directory", &RunResult::directory)
      .def_property_readonly("arrived", [](const RunResult& r) {
        return std::all_of(r.statuses.begin(), r.statuses.end(), [](const std::string& s) { return s == "arrived"; });
      }, "True when every agent arrived");

  m.def("simulate", &simulate, "scenario"_a, "out"_a = py::none(), "integrator"_a = py::none(),
        "Runs the scenario in-process (the same code as swirl_sim). With `out`, also writes the run directory.");

  py::class_<Command>(m, "Command", "u_i of eq. 18 and its terms [m/s].")
      .def_readonly("u", &Command::u)
      .def_readonly("ug", &Command::ug, "PRF, eq. 11")
      .def_readonly("ucr", &Command::ucr, "radial CRF, eq. 15")
      .def_readonly("uct", &Command::uct, "tangential CRF, eq. 16")
      .def_readonly("uo", &Command::uo, "obstacle guard, eq. 28")
      .def_readonly("us", &Command::us, "what the safety filter removed: u = ug + ucr + uct + uo + us");
  m.def(
      "compute_command",
      [](const AgentParams& agent, const Eigen::VectorXd& x, const std::vector<std::pair<Eigen::VectorXd, double>>& neighbours,
         const std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>>& boundary, double dt) {
        if (!(dt >= 0.0) || !std::isfinite(dt)) throw py::value_error("compute_command: dt must be >= 0 s");
        if (agent.purpose.kind == PurposeKind::Harmonic)
          throw py::value_error("compute_command: a harmonic agent's PRF needs its map; use simulate()");
        std::vector<std::pair<Vec3, double>> n;
        for (const auto& [o, r] : neighbours) n.push_back({point(o, "neighbours offset"), r});
        std::vector<std::pair<Vec3, Vec3>> b;
        for (const auto& [o, nrm] : boundary) b.push_back({point(o, "boundary offset"), point(nrm, "boundary normal")});
        return computeCommand(agent, point(x, "x"), sensingOf(n, b), nullptr, dt);
      },
      "agent"_a, "x"_a, "neighbours"_a = std::vector<std::pair<Eigen::VectorXd, double>>{},
      "boundary"_a = std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>>{}, "dt"_a = 0.0,
      "u_i of eq. 18 for `agent` at `x`, seeing `neighbours` as (x_j - x_i, rho_j) and `boundary` as "
      "(p - x_i, unit normal out of the obstacle). `dt` [s] is the step the command is for: the safety filter "
      "keeps that step free of overlap; 0 is continuous time (only bodies in contact bound u).");
}
