#pragma once
// The run's verdict and exit code (docs/scenarios.md, "Exit codes"), from its report alone, so
// that hil-rig, the suite runner and the tests decide it the same way.
#include <string>

#include <nlohmann/json.hpp>

namespace hil::rig {

struct Verdict {
  int exit_code = 0;   // hil::rt::ExitCode
  std::string reason;  // "passed", "criterion failed", "dut never answered", ...
  std::string detail;  // one line: what failed, with the figure
  bool passed() const noexcept { return exit_code == 0; }
};

struct RunEndFacts {
  bool interrupted = false;
  bool timed_out = false;
  bool open_ended = false;  // --duration 0: a service run, whose normal end is a signal
};

// Precedence: interrupted (130), rig error (6), the DUT refused or a wrong link peer (1: the more
// specific diagnosis of a run without answers), the DUT never answered (5), a failed criterion
// (1), nothing judged (3), passed (0).
Verdict decide_verdict(const nlohmann::json& report, const RunEndFacts& end);

nlohmann::json to_json(const Verdict& v);

}  // namespace hil::rig
