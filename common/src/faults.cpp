#include "swirl/faults.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace swirl {

namespace {

[[noreturn]] void bad(FaultKind kind, const std::string& text, const std::string& why) {
  throw ScenarioError("command line", 0, flagOf(kind), text, why);
}

double number(FaultKind kind, const std::string& text, const std::string& part, const std::string& what) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(part, &used);
  } catch (const std::exception&) {
  }
  if (used != part.size() || part.empty() || !std::isfinite(v)) bad(kind, text, "'" + part + "' is not " + what);
  return v;
}

int identifier(FaultKind kind, const std::string& text, const std::string& part) {
  const double v = number(kind, text, part, "an agent id");
  if (v < 0 || v != std::floor(v) || v > 2147483647.0) bad(kind, text, "'" + part + "' is not an agent id >= 0");
  return static_cast<int>(v);
}

Vec3 point(FaultKind kind, const std::string& text, const std::string& part, int dimension) {
  std::vector<double> v;
  std::stringstream in(part);
  std::string c;
  while (std::getline(in, c, ',')) v.push_back(number(kind, text, c, "a coordinate in metres"));
  if (static_cast<int>(v.size()) != dimension)
    bad(kind, text, "'" + part + "' needs " + std::to_string(dimension) + " coordinates");
  return Vec3(v[0], v[1], dimension == 3 ? v[2] : 0.0);
}

}  // namespace

const char* flagOf(FaultKind kind) {
  switch (kind) {
    case FaultKind::Kill: return "--kill";
    case FaultKind::Freeze: return "--freeze";
    case FaultKind::Add: return "--add";
    case FaultKind::Leave: return "--leave";
  }
  return "--fault";
}

ScheduledFault parseFault(FaultKind kind, const std::string& text, const Scenario& scenario) {
  ScheduledFault f;
  f.kind = kind;
  f.text = text;
  const std::size_t at = text.rfind('@');
  if (at == std::string::npos) bad(kind, text, "expected ...@T, T the simulation time in seconds");
  const std::string what = text.substr(0, at);
  std::string when = text.substr(at + 1);
  if (kind == FaultKind::Freeze) {
    const std::size_t colon = when.find(':');
    if (colon == std::string::npos) bad(kind, text, "expected ID@T:SECONDS");
    f.seconds = number(kind, text, when.substr(colon + 1), "a duration in seconds");
    if (!(f.seconds > 0)) bad(kind, text, "the duration must be > 0 s");
    when = when.substr(0, colon);
  }
  f.time = number(kind, text, when, "a time in seconds");
  if (f.time < 0) bad(kind, text, "the time must be >= 0 s");
  if (kind != FaultKind::Add) {
    f.id = identifier(kind, text, what);
    return f;
  }
  if (what.find('{') != std::string::npos) {
    f.agent = parseAgentSpec(scenario, what, std::string(flagOf(kind)) + " '" + text + "'");
  } else {
    const std::size_t a = what.find(':');
    const std::size_t b = a == std::string::npos ? a : what.find(':', a + 1);
    if (b == std::string::npos) bad(kind, text, "expected ID:X,Y:GX,GY@T or {agent keys}@T");
    const int id = identifier(kind, text, what.substr(0, a));
    f.agent = agentFromDefaults(scenario, id, point(kind, text, what.substr(a + 1, b - a - 1), scenario.dimension),
                                point(kind, text, what.substr(b + 1), scenario.dimension));
    f.agent.crf.axis = scenario.agent_defaults.crf.axis;
  }
  f.id = f.agent.id;
  return f;
}

void checkFaults(const std::vector<ScheduledFault>& faults, const Scenario& scenario) {
  std::set<int> known;
  for (const AgentParams& a : scenario.agents) known.insert(a.id);
  std::vector<const ScheduledFault*> by_time;
  for (const ScheduledFault& f : faults) by_time.push_back(&f);
  std::stable_sort(by_time.begin(), by_time.end(),
                   [](const ScheduledFault* a, const ScheduledFault* b) { return a->time < b->time; });
  for (const ScheduledFault* f : by_time) {
    const bool in_run = known.count(f->id) > 0;
    if (f->kind == FaultKind::Add && in_run)
      throw ScenarioError("command line", 0, flagOf(f->kind), f->text,
                          "agent " + std::to_string(f->id) + " is already in the run");
    if (f->kind != FaultKind::Add && !in_run)
      throw ScenarioError("command line", 0, flagOf(f->kind), f->text,
                          "no agent " + std::to_string(f->id) + " in the scenario or added before");
    known.insert(f->id);
  }
}

}  // namespace swirl
