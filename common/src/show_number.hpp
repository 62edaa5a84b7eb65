#pragma once
// A number as an error message shows it: ten significant digits. Internal to swirl_core.

#include <sstream>
#include <string>

namespace swirl::detail {

inline std::string showNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace swirl::detail
