#pragma once
// Command-line checks with messages that name the flag and the value (CLI11's own print the whole double range).

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

namespace swirl::cli {

/// A finite number for which `ok` holds; the message says what was wanted and what came.
template <class Predicate>
CLI::Validator number(Predicate ok, const std::string& wanted) {
  return CLI::Validator(
      [ok, wanted](std::string& text) -> std::string {
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && std::isfinite(v) && ok(v)) return "";
        } catch (const std::exception&) {
        }
        return "must be a number " + wanted + ", got '" + text + "'";
      },
      wanted);
}

inline CLI::Validator positive() {
  return number([](double v) { return v > 0.0; }, "> 0");
}

inline CLI::Validator nonNegative() {
  return number([](double v) { return v >= 0.0; }, ">= 0");
}

}  // namespace swirl::cli
