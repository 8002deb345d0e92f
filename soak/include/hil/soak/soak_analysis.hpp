#pragma once
// Turns a soak record into figures and a verdict: resource trends (least-squares slope after the
// warm-up), loop timing per interval, link / DUT / telemetry errors, log volume with its 24 h
// projection, and every configured threshold checked. The result is JSON (the report's data);
// report_markdown() renders it.
#include <nlohmann/json.hpp>
#include <string>

#include "hil/soak/soak_config.hpp"
#include "hil/soak/soak_record.hpp"

namespace hil::soak {

// Throws std::runtime_error naming the file, the key and the expected type when a final report
// (rig.json, monitor.json) or run.json has a value of the wrong type.
nlohmann::json analyse_soak(const SoakRecord& record, const SoakConfig& config);

// A Markdown report of analyse_soak()'s result; `plot_file` is linked when not empty.
std::string report_markdown(const nlohmann::json& analysis, const std::string& plot_file);

// The verdict ("verdict" in the analysis):
//   pass        every configured check passed (and at least one was judged)      exit 0
//   fail        a check failed (a threshold, a clean exit, the run ended early)  exit 1
//   not judged  none failed, but a configured check had no data to judge it by,  exit 3
//               or no check was judged at all
// A check without a limit is "not checked" and does not count. docs/soak.md.
inline constexpr const char* kVerdictPass = "pass";
inline constexpr const char* kVerdictFail = "fail";
inline constexpr const char* kVerdictNotJudged = "not judged";

// True when the verdict is pass.
bool soak_passed(const nlohmann::json& analysis);
// The exit code of the verdict: 0 pass, 1 fail, 3 not judged (hil::rt::ExitCode).
int soak_exit_code(const nlohmann::json& analysis);
// "PASS", "FAIL" or "NOT JUDGED".
std::string verdict_label(const nlohmann::json& analysis);

}  // namespace hil::soak
