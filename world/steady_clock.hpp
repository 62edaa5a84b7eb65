#pragma once
// Wall-clock helpers of the world process: deadlines, leases and rates are in wall seconds.

#include <chrono>
#include <cstdio>
#include <string>

namespace swirl {

using Clock = std::chrono::steady_clock;

/// The wall-clock time `seconds` from now.
inline Clock::time_point after(double seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

inline double secondsSince(Clock::time_point then) {
  return std::chrono::duration<double>(Clock::now() - then).count();
}

/// "1.5 s": a duration as the event log shows it.
inline std::string secondsText(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g s", s);
  return text;
}

}  // namespace swirl
