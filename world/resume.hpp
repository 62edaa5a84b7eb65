#pragma once
// Resuming a killed world run (swirl_world --resume) from the last complete step of its record.

#include "swirl/recorder.hpp"
#include "swirl/scenario.hpp"
#include "swirl/world_model.hpp"

#include <string>
#include <vector>

namespace swirl {

/// Puts the world model where the record in `out_dir` left it at its last complete step: the step, the time, the
/// run's measures, and the failed bodies and the agents that had gone. Returns the agents still moving then:
/// they are expected back (their announcements are transient-local, so a new world reads them). Throws
/// ScenarioError when `out_dir` is not a killed run.
std::vector<RecordedAgent> restoreRecordedRun(const std::string& out_dir, const Scenario& scenario,
                                              WorldModel& model);

/// The parameters of a recorded agent: the scenario's defaults with what the record kept.
AgentParams recordedParams(const Scenario& scenario, const RecordedAgent& r);

}  // namespace swirl
