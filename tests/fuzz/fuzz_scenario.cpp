// libFuzzer target: the scenario loader. Any text is either a scenario that keeps the loader's promises or a
// ScenarioError; nothing else may come out of it (no other exception, no crash, no sanitizer report).
#include "swirl/scenario.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

namespace {

/// What the loader promises of every scenario it accepts (docs/scenarios.md); a broken promise aborts.
void require(bool promise, const char* what) {
  if (promise) return;
  std::fprintf(stderr, "fuzz_scenario: an accepted scenario breaks a promise: %s\n", what);
  std::abort();
}

void checkPromises(const swirl::Scenario& s) {
  require(s.dimension == 2 || s.dimension == 3, "dimension is 2 or 3");
  for (int k = 0; k < s.dimension; ++k) require(s.workspace_max[k] > s.workspace_min[k], "workspace max > min");
  require(std::isfinite(s.run.dt) && s.run.dt > 0.0, "dt is finite and > 0");
  require(std::isfinite(s.run.duration) && s.run.duration > 0.0, "duration is finite and > 0");
  require(!s.agents.empty(), "at least one agent");
  std::set<int> ids;
  for (const swirl::AgentParams& a : s.agents) {
    require(ids.insert(a.id).second, "ids are unique");
    require(std::isfinite(a.radius) && a.radius > 0.0, "radius is finite and > 0");
    require(std::isfinite(a.sensing_range) && a.sensing_range > 0.0, "sensing range is finite and > 0");
    for (int k = 0; k < s.dimension; ++k) {
      require(std::isfinite(a.start[k]) && std::isfinite(a.goal[k]), "start and goal are finite");
      require(a.start[k] >= s.workspace_min[k] && a.start[k] <= s.workspace_max[k], "the start is in the workspace");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    checkPromises(swirl::parseScenario(text, "fuzz.yaml"));
  } catch (const swirl::ScenarioError&) {
    // bad input, named: what we want
  }
  return 0;
}
