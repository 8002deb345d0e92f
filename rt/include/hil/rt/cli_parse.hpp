#pragma once
// Command-line parsing with the exit-code table: CLI11's own codes (105-114) all mean "bad
// option", so every program exits kExitUsage for them. Header-only: CLI11 is header-only too, and
// only the apps include it.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "hil/rt/exit_codes.hpp"

namespace hil::rt {

// Parses argv; returns -1 to go on, or the exit code (0 after --help, kExitUsage for an error,
// which CLI11 has printed).
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return -1;
}

// A number in [lo, hi] (or (lo, hi] with lower_open), for every floating-point option of every
// binary: unlike CLI::Range, CLI::PositiveNumber and CLI::NonNegativeNumber it refuses NaN and
// +-inf (every comparison with NaN is false, so they let it through). `unit` ("seconds") goes into
// the message: "'nan' is not a number of seconds in [0.001, 86400]".
inline CLI::Validator finite_range(double lo, double hi, std::string unit = "",
                                   bool lower_open = false) {
  const std::string of = unit.empty() ? std::string() : " of " + unit;
  // No upper bound (DBL_MAX) reads as "(0, inf)": the 309 digits of DBL_MAX say nothing.
  const std::string range = hi == std::numeric_limits<double>::max()
                                ? fmt::format("{}{}, inf) (finite)", lower_open ? "(" : "[", lo)
                                : fmt::format("{}{}, {}]", lower_open ? "(" : "[", lo, hi);
  return CLI::Validator(
      [lo, hi, lower_open, of, range](const std::string& text) -> std::string {
        double v = 0;
        const bool ok = CLI::detail::lexical_cast(text, v) && std::isfinite(v) &&
                        (lower_open ? v > lo : v >= lo) && v <= hi;
        return ok ? std::string() : fmt::format("'{}' is not a number{} in {}", text, of, range);
      },
      "in " + range);
}

// (0, hi]: a period, a rate, a scale.
inline CLI::Validator finite_positive(double hi = std::numeric_limits<double>::max(),
                                      std::string unit = "") {
  return finite_range(0.0, hi, std::move(unit), true);
}

}  // namespace hil::rt
