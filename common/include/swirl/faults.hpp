#pragma once
// Faults scheduled at simulation times, for the in-process simulator: the launcher's --kill, --freeze, --add and
// --leave, with the same spellings.

#include "swirl/scenario.hpp"

#include <string>
#include <vector>

namespace swirl {

enum class FaultKind {
  Kill,    ///< the agent dies; its body stays frozen in place, as in the world
  Freeze,  ///< the agent holds still for `seconds`, then carries on (a stopped process)
  Add,     ///< a new agent joins
  Leave,   ///< the agent leaves the run; its body goes
};

struct ScheduledFault {
  FaultKind kind = FaultKind::Kill;
  int id = 0;
  double time = 0.0;     ///< when [s]
  double seconds = 0.0;  ///< Freeze: how long [s]
  AgentParams agent;     ///< Add: the agent that joins
  std::string text;      ///< the flag's value as given, for messages
};

/// One flag's value: "ID@T" (kill, leave), "ID@T:SECONDS" (freeze), "ID:X,Y[,Z]:GX,GY[,GZ]@T" or
/// "{id: 9, start: [..], goal: [..], ...}@T" (add). Throws ScenarioError naming `flag` and the text.
ScheduledFault parseFault(FaultKind kind, const std::string& text, const Scenario& scenario);

/// Checks a schedule against the scenario: every kill, freeze and leave names an agent of the scenario or one
/// added earlier, and no agent is added twice. Throws ScenarioError naming the flag and the value.
void checkFaults(const std::vector<ScheduledFault>& faults, const Scenario& scenario);

/// The flag that spells a kind: "--kill", "--freeze", "--add", "--leave".
const char* flagOf(FaultKind kind);

}  // namespace swirl
