#include "swirl/recorder.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace swirl {
namespace {

std::FILE* openFile(const std::string& path, const char* header) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot be written: " + std::strerror(errno));
  std::fputs(header, f);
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

RunRecorder::RunRecorder(const std::string& directory) : directory_(directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw std::runtime_error(directory + ": cannot be created: " + ec.message());
  trajectories_ = openFile(directory + "/trajectories.csv",
                           "step,time,id,status,x,y,z,vx,vy,vz,ugx,ugy,ugz,ucrx,ucry,ucrz,uctx,ucty,uctz,uox,uoy,uoz\n");
  events_ = openFile(directory + "/events.csv", "step,time,id,event,detail\n");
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
  for (std::size_t s = 0; s < agents.size(); ++s) {
    const AgentRecord& a = agents[s];
    if (!a.present()) continue;
    const Command c = s < commands_by_slot.size() && a.moving() ? commands_by_slot[s] : Command{};
    if (c.replans > 0) replans_[a.params.id] = c.replans;
    line_.clear();
    line_ += std::to_string(world.stepIndex());
    line_.push_back(',');
    put(line_, world.time());
    line_ += "," + std::to_string(a.params.id) + "," + toString(a.status);
    for (const Vec3* v : {&a.position, &c.u, &c.ug, &c.ucr, &c.uct, &c.uo}) put(line_, *v);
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
    std::fprintf(events_, "%ld,%.17g,%d,%s,\"%s\"\n", e.step, e.time, e.id, e.kind.c_str(), detail.c_str());
  }
  std::fflush(events_);
}

void RunRecorder::writeSummary(const WorldModel& world, bool complete) {
  nlohmann::json agents = nlohmann::json::array();
  for (const AgentRecord& a : world.agents()) {
    agents.push_back({{"id", a.params.id},
                      {"status", toString(a.status)},
                      {"radius", a.params.radius},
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
