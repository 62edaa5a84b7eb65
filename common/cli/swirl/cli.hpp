#pragma once
// What swirl's command-line programs share: checks with messages that name the flag and the value (CLI11's own
// print the whole double range), and the mapping of failures to exit statuses.

#include "swirl/scenario.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>
#include <optional>
#include <string>

namespace swirl::cli {

/// The exit statuses every swirl program shares. swirl_agent adds 3 (rejected) and 4 (the run ended first);
/// swirl_campaign adds 3 (a promise did not hold); swirl_audit adds 3 (FCL found a collision).
enum ExitStatus : int {
  kSuccess = 0,
  kFailure = 1,   ///< anything else that stopped the program
  kBadInput = 2,  ///< a bad command line, scenario file or value; the message names it
};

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

/// A check that returns why a value is wrong (empty when it is right), as a validator.
inline CLI::Validator fromCheck(std::string (*check)(const std::string&), const std::string& wanted) {
  return CLI::Validator([check](std::string& text) { return check(text); }, wanted);
}

/// Parses the command line. Returns the exit status when the program must stop now: 0 after --help, 2 for a bad
/// command line (CLI11 has printed why).
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kSuccess : kBadInput;
  }
  return std::nullopt;
}

/// Runs a program's work and maps what escapes it to the exit statuses: 2 for bad input (the message names the
/// file, line, field and value), 1 for any other failure.
template <class Work>
int exitStatusOf(Work&& work) {
  try {
    return work();
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kFailure;
  }
}

}  // namespace swirl::cli
