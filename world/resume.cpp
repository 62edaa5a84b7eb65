#include "resume.hpp"

#include <stdexcept>

namespace swirl {

std::vector<RecordedAgent> restoreRecordedRun(const std::string& out_dir, const Scenario& scenario,
                                              WorldModel& model) {
  RecordedRun run;
  try {
    run = prepareResume(out_dir);
  } catch (const std::runtime_error& e) {  // a directory that is not a killed run: bad input
    throw ScenarioError(out_dir, 0, "--resume", out_dir, e.what());
  }
  model.resumeAt(run.step, run.time, run.min_separation, run.overlaps, run.min_obstacle_clearance,
                 run.obstacle_overlaps);
  model.note(-1, EventKind::Resume, "from step " + std::to_string(run.step) + " at t = " + std::to_string(run.time) + " s");
  std::vector<RecordedAgent> expected_back;
  for (const RecordedAgent& r : run.agents) {
    if (r.in_workspace && (r.status == AgentStatus::Active || r.status == AgentStatus::Arrived)) {
      expected_back.push_back(r);
      continue;
    }
    model.restoreAgent(recordedParams(scenario, r), r.position, r.status,
                       r.in_workspace && r.status == AgentStatus::Failed, r.arrival_time, r.path_length,
                       r.max_curvature);
  }
  return expected_back;
}

AgentParams recordedParams(const Scenario& scenario, const RecordedAgent& r) {
  AgentParams p = scenario.agent_defaults;
  p.id = r.id;
  p.radius = r.radius;
  p.sensing_range = r.sensing_range;
  p.target_radius = r.target_radius;
  p.start = r.start;
  p.goal = r.goal;
  if (r.finish_direction != Vec3::Zero()) {
    p.purpose.kind = PurposeKind::Constant;
    p.purpose.velocity = r.finish_direction;
  }
  return p;
}

}  // namespace swirl
