#pragma once
// Command-line parsing with the exit-code table: CLI11's own codes (105-114) all mean "bad
// option", so every program exits kExitUsage for them. Header-only: CLI11 is header-only too, and
// only the apps include it.
#include <CLI/CLI.hpp>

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

}  // namespace hil::rt
