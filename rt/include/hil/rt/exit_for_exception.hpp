#pragma once
// The exit code of a run that an exception ended, as docs/exit-codes.md gives it. One mapping for
// every hil-* main: a bad preset or configuration file (ConfigError) and an output that cannot be
// opened (OutputOpenError) are found before anything runs, so they are usage errors (2); any other
// exception stopped the work itself (6).
#include <exception>

#include "hil/rt/config_error.hpp"
#include "hil/rt/exit_codes.hpp"
#include "hil/rt/output_file.hpp"

namespace hil::rt {

inline ExitCode exit_code_for(const std::exception& e) noexcept {
  if (dynamic_cast<const ConfigError*>(&e) != nullptr ||
      dynamic_cast<const OutputOpenError*>(&e) != nullptr) {
    return kExitUsage;
  }
  return kExitRuntimeError;
}

}  // namespace hil::rt
