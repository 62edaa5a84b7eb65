// libFuzzer target: the scenario loader. Any text is either a scenario or a ScenarioError; nothing else may come
// out of it (no other exception, no crash, no sanitizer report).
#include "swirl/scenario.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const swirl::Scenario s = swirl::parseScenario(text, "fuzz.yaml");
    (void)s;
  } catch (const swirl::ScenarioError&) {
    // bad input, named: what we want
  }
  return 0;
}
