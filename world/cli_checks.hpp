#pragma once
// Command-line checks with messages that name the flag and the value (CLI11's own print the whole double range).

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

namespace swirl::cli {

inline CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && std::isfinite(v) && v > 0.0) return "";
        } catch (const std::exception&) {
        }
        return "must be a number > 0, got '" + text + "'";
      },
      "> 0");
}

inline CLI::Validator nonNegative() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && std::isfinite(v) && v >= 0.0) return "";
        } catch (const std::exception&) {
        }
        return "must be a number >= 0, got '" + text + "'";
      },
      ">= 0");
}

}  // namespace swirl::cli
