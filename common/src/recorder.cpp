#include "swirl/recorder.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <limits>
#include <fstream>
#include <stdexcept>

namespace swirl {
namespace {

std::FILE* openFile(const std::string& path, const char* header, bool append) {
  std::FILE* f = std::fopen(path.c_str(), append ? "a" : "w");
  if (!f) throw std::runtime_error(path + ": cannot be written: " + std::strerror(errno));
  if (!append) std::fputs(header, f);
  std::fflush(f);
  return f;
}

/// Appends ",x,y,z" in the shortest form that reads back to the same doubles (std::to_chars: exact, and several
/// times faster than printf's %.17g, which was a good part of a lockstep step).
void put(std::string& line, const Vec3& v) {
  char buffer[32];
  for (int i = 0; i < 3; ++i) {
    line.push_back(',');
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v[i]).ptr;
    line.append(buffer, end);
  }
}

void put(std::string& line, double v) {
  char buffer[32];
  line.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
}

nlohmann::json triple(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json numberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

RunRecorder::RunRecorder(const std::string& directory, bool append, bool robot_columns)
    : directory_(directory), robot_columns_(robot_columns) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw std::runtime_error(directory + ": cannot be created: " + ec.message());
  const std::string header =
      std::string("step,time,id,status,x,y,z,vx,vy,vz,ugx,ugy,ugz,ucrx,ucry,ucrz,uctx,ucty,uctz,uox,uoy,uoz,usx,usy,usz") +
      (robot_columns ? ",theta,v,omega,ax,ay,az\n" : "\n");
  trajectories_ = openFile(directory + "/trajectories.csv", header.c_str(), append);
  events_ = openFile(directory + "/events.csv", "step,time,id,event,detail\n", append);
}

RunRecorder::~RunRecorder() {
  if (trajectories_) std::fclose(trajectories_);
  if (events_) std::fclose(events_);
}

void RunRecorder::copyScenario(const std::string& path) {
  std::error_code ec;
  std::filesystem::copy_file(path, directory_ + "/scenario.yaml", std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) throw std::runtime_error(directory_ + "/scenario.yaml: cannot be written: " + ec.message());
}

void RunRecorder::onStep(const WorldModel& world, const std::vector<Command>& commands_by_slot) {
  const auto& agents = world.agents();
  for (std::size_t s = 0; s < agents.size() && s < commands_by_slot.size(); ++s)  // kept whatever is recorded
    if (agents[s].present() && agents[s].moving() && commands_by_slot[s].replans > 0)
      replans_[agents[s].params.id] = commands_by_slot[s].replans;
  if (!record_.trajectories || world.stepIndex() % record_.every != 0) return;
  for (std::size_t s = 0; s < agents.size(); ++s) {
    const AgentRecord& a = agents[s];
    if (!a.present()) continue;
    const Command c = s < commands_by_slot.size() && a.moving() ? commands_by_slot[s] : Command{};
    line_.clear();
    line_ += std::to_string(world.stepIndex());
    line_.push_back(',');
    put(line_, world.time());
    line_ += "," + std::to_string(a.params.id) + "," + toString(a.status);
    for (const Vec3* v : {&a.position, &c.u, &c.ug, &c.ucr, &c.uct, &c.uo, &c.us}) put(line_, *v);
    if (robot_columns_) {
      // The heading now, and the command of this row's step: (v, omega) for a unicycle, a for a double integrator.
      const bool unicycle = a.params.dynamics.kind == DynamicsKind::Unicycle;
      const bool accelerates = a.params.dynamics.kind == DynamicsKind::DoubleIntegrator;
      put(line_, Vec3(unicycle ? a.motion.heading : 0.0, unicycle ? c.actuation.x() : 0.0,
                      unicycle ? c.actuation.y() : 0.0));
      put(line_, accelerates ? c.actuation : Vec3(Vec3::Zero()));
    }
    line_.push_back('\n');
    std::fwrite(line_.data(), 1, line_.size(), trajectories_);
  }
  std::fflush(trajectories_);
}

void RunRecorder::onEvents(const std::vector<Event>& events) {
  for (const Event& e : events) {
    std::string detail = e.detail;
    for (char& ch : detail)
      if (ch == '"') ch = '\'';
    std::fprintf(events_, "%ld,%.17g,%d,%s,\"%s\"\n", e.step, e.time, e.id, toString(e.kind), detail.c_str());
  }
  std::fflush(events_);
}

void RunRecorder::writeSummary(const WorldModel& world, bool complete) {
  nlohmann::json agents = nlohmann::json::array();
  for (const AgentRecord& a : world.agents()) {
    agents.push_back({{"id", a.params.id},
                      {"status", toString(a.status)},
                      {"radius", a.params.radius},
                      {"model", modelName(a.params.dynamics.kind)},
                      {"sensing_range", a.params.sensing_range},
                      {"target_radius", a.params.target_radius},
                      {"start", triple(a.params.start)},
                      {"goal", triple(a.params.goal)},
                      {"finish_direction", triple(finishDirection(a.params))},
                      {"arrival_time", numberOrNull(a.arrival_time)},
                      {"path_length", a.path_length},
                      {"replans", replans_.count(a.params.id) ? replans_.at(a.params.id) : 0},
                      {"max_curvature", a.max_curvature},
                      {"final_position", triple(a.position)}});
    const ShapeParams& shape = a.params.shape;
    if (shape.kind == ShapeKind::Capsule)
      agents.back()["shape"] = {{"type", "capsule"}, {"radius", shape.radius}, {"length", shape.length},
                                {"heading", shape.heading}};
    if (shape.kind == ShapeKind::Box)
      agents.back()["shape"] = {{"type", "box"}, {"length", shape.length}, {"width", shape.width},
                                {"heading", shape.heading}};
  }
  const Scenario& sc = world.scenario();
  nlohmann::json summary = {
      {"scenario", sc.name},
      {"complete", complete},
      {"dimension", sc.dimension},
      {"integrator", sc.run.integrator == Integrator::Euler ? "euler" : "rk4"},
      {"dt", sc.run.dt},
      {"steps", world.stepIndex()},
      {"time", world.time()},
      {"agents", agents},
      {"min_separation", numberOrNull(world.minSeparation())},
      {"overlaps", world.overlaps()},
      {"min_obstacle_clearance", numberOrNull(world.minObstacleClearance())},
      {"obstacle_overlaps", world.obstacleOverlaps()},
  };
  if (!counters_.empty()) summary["counters"] = counters_;
  const std::string path = directory_ + "/summary.json";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(tmp + ": cannot be written");
    out << summary.dump(2) << "\n";
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace swirl

namespace swirl {
namespace {

AgentStatus statusOfRow(const std::string& name) {
  if (const auto status = statusNamed(name)) return *status;
  throw std::runtime_error("unknown status '" + name + "'");
}

Vec3 vec(const nlohmann::json& j) { return Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()); }

double number(const nlohmann::json& j, const char* key, double otherwise) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : otherwise;
}

/// An agent's geometry and measures, as summary.json has them.
void fillFromSummary(RecordedAgent& a, const nlohmann::json& j) {
  a.radius = j.at("radius").get<double>();
  a.sensing_range = j.at("sensing_range").get<double>();
  a.target_radius = j.at("target_radius").get<double>();
  a.start = vec(j.at("start"));
  a.goal = vec(j.at("goal"));
  a.finish_direction = vec(j.at("finish_direction"));
  a.arrival_time = number(j, "arrival_time", std::numeric_limits<double>::quiet_NaN());
  a.path_length = number(j, "path_length", 0.0);
  a.max_curvature = number(j, "max_curvature", 0.0);
}

/// Where one step's rows begin in trajectories.csv, and how many there are.
struct StepRows {
  long step = 0;
  std::size_t begin = 0;
  int rows = 0;
};

/// The steps of trajectories.csv's text (a half-written last line already cut), in order.
std::vector<StepRows> stepsOf(const std::string& text, std::size_t header_end) {
  std::vector<StepRows> steps;
  for (std::size_t at = header_end + 1; at < text.size();) {
    const std::size_t end = text.find('\n', at);
    const long step = std::strtol(text.c_str() + at, nullptr, 10);
    if (steps.empty() || steps.back().step != step) steps.push_back({step, at, 0});
    ++steps.back().rows;
    at = end + 1;
  }
  return steps;
}

/// The run's measures and every agent's entry in summary.json, by id.
std::map<int, nlohmann::json> readSummary(const std::string& directory, RecordedRun& run) {
  std::ifstream sj(directory + "/summary.json");
  if (!sj) throw std::runtime_error(directory + "/summary.json: cannot be read");
  const nlohmann::json summary = nlohmann::json::parse(sj, nullptr, false);
  if (summary.is_discarded()) throw std::runtime_error(directory + "/summary.json: not valid JSON");
  std::map<int, nlohmann::json> by_id;
  for (const auto& a : summary.at("agents")) by_id[a.at("id").get<int>()] = a;
  run.min_separation = number(summary, "min_separation", std::numeric_limits<double>::infinity());
  run.min_obstacle_clearance = number(summary, "min_obstacle_clearance", std::numeric_limits<double>::infinity());
  run.overlaps = static_cast<long>(number(summary, "overlaps", 0));
  run.obstacle_overlaps = static_cast<long>(number(summary, "obstacle_overlaps", 0));
  return by_id;
}

/// The agents in the rows of one step (step,time,id,status,x,y,z,...), with what summary.json has of each.
void readStepRows(const std::string& text, const StepRows& rows, const std::map<int, nlohmann::json>& by_id,
                  const std::string& directory, RecordedRun& run) {
  std::size_t at = rows.begin;
  for (int r = 0; r < rows.rows; ++r) {
    const std::size_t end = text.find('\n', at);
    std::vector<std::string> cells;
    std::size_t from = at;
    for (int c = 0; c < 7; ++c) {
      const std::size_t comma = text.find(',', from);
      cells.push_back(text.substr(from, comma - from));
      from = comma + 1;
    }
    at = end + 1;
    RecordedAgent a;
    run.time = std::stod(cells[1]);
    a.id = std::stoi(cells[2]);
    a.status = statusOfRow(cells[3]);
    a.position = Vec3(std::stod(cells[4]), std::stod(cells[5]), std::stod(cells[6]));
    const auto it = by_id.find(a.id);
    if (it == by_id.end())
      throw std::runtime_error(directory + "/summary.json: agent " + std::to_string(a.id) + " is missing");
    fillFromSummary(a, it->second);
    run.agents.push_back(a);
  }
}

}  // namespace

RecordedRun prepareResume(const std::string& directory) {
  const std::string path = directory + "/trajectories.csv";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::size_t header_end = text.find('\n');
  if (header_end == std::string::npos || text.rfind("step,time,id,status", 0) != 0)
    throw std::runtime_error(path + ": not a swirl trajectories.csv");
  text.resize(text.rfind('\n') + 1);  // a half-written last line goes
  const std::vector<StepRows> steps = stepsOf(text, header_end);
  if (steps.empty())
    throw std::runtime_error(path + ": no step was recorded (nothing is, with run.record.trajectories: false); start "
                             "the run again");
  // The last step may have been cut between its rows: then resume at the one before.
  std::size_t last = steps.size() - 1;
  if (last > 0 && steps[last].rows < steps[last - 1].rows) --last;

  RecordedRun run;
  run.step = steps[last].step;
  const std::map<int, nlohmann::json> by_id = readSummary(directory, run);
  readStepRows(text, steps[last], by_id, directory, run);
  // The agents with no row at that step (left, rejected, removed) are kept as the summary has them.
  for (const auto& [id, j] : by_id) {
    if (std::any_of(run.agents.begin(), run.agents.end(), [&](const RecordedAgent& a) { return a.id == id; })) continue;
    RecordedAgent a;
    a.id = id;
    a.status = statusOfRow(j.at("status").get<std::string>());
    a.position = vec(j.at("final_position"));
    fillFromSummary(a, j);
    a.in_workspace = false;
    run.agents.push_back(a);
  }
  // Cut the file back to just before the resume step: the resumed world records it again.
  std::filesystem::resize_file(path, steps[last].begin);
  return run;
}

}  // namespace swirl
