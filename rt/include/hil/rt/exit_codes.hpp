#pragma once
// The exit codes of every hil-* program: one table, printed at the end of each --help and in the
// README. A failed run is never 0.
#include <string>

namespace hil::rt {

enum ExitCode : int {
  kExitOk = 0,             // the run passed (or the command did what it was asked)
  kExitFailed = 1,         // the run's verdict failed: a check or criterion failed, soak FAIL
  kExitUsage = 2,          // bad option or configuration file: nothing was run
  kExitNotJudged = 3,      // nothing could be judged (a check that saw nothing does not pass)
  kExitRtRefused = 4,      // --require-rt and the real-time configuration was not granted
  kExitPeerMissing = 5,    // the peer never answered or went silent (DUT, rig, telemetry)
  kExitRuntimeError = 6,   // a device, file, DDS or internal error stopped the run
  kExitInterrupted = 130,  // stopped by SIGINT/SIGTERM before the end (128 + SIGINT)
};

// The table as text, for --help epilogues.
inline std::string exit_code_table() {
  return "Exit codes (every hil-* program):\n"
         "  0    passed / done\n"
         "  1    the verdict failed (a check or criterion failed, soak FAIL)\n"
         "  2    bad option or configuration file; nothing was run\n"
         "  3    nothing could be judged\n"
         "  4    --require-rt: real-time configuration not granted\n"
         "  5    the peer never answered or went silent (DUT, rig, telemetry)\n"
         "  6    device, file, DDS or internal error\n"
         "  130  interrupted by SIGINT/SIGTERM\n";
}

}  // namespace hil::rt
