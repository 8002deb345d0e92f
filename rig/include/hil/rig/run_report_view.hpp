#pragma once
// Reading a run report (rig_report.hpp's make_report plus the scenario engine's keys: scenario,
// verdict, criteria, timeline, trace, histograms) without ever throwing: any key may be missing
// (an older report, a run that stopped before the loop started) and a NaN written to JSON comes
// back as null. The JUnit and HTML renderers read through these.
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace hil::rig {

// The member `key` of `j`, or a null value when `j` is no object or has no such member.
const nlohmann::json& member(const nlohmann::json& j, std::string_view key);
// A number (NaN when missing, null or not a number), a string (fallback likewise).
double number_at(const nlohmann::json& j, std::string_view key,
                 double fallback = std::numeric_limits<double>::quiet_NaN());
double as_number(const nlohmann::json& value);  // NaN unless a number
std::string string_at(const nlohmann::json& j, std::string_view key,
                      std::string_view fallback = "");
bool bool_at(const nlohmann::json& j, std::string_view key, bool fallback = false);
// An array of numbers (null / non-numbers become NaN); empty when not an array.
std::vector<double> numbers_of(const nlohmann::json& array);

// How the run ended: verdict exit code 0 passed, 1 a criterion failed, anything else (or no
// verdict at all) could not be judged.
enum class RunOutcome { kPassed, kFailed, kNotJudged };
RunOutcome run_outcome(const nlohmann::json& report);
std::string outcome_label(RunOutcome outcome);             // "PASS", "FAIL", "ERROR"
std::string verdict_reason(const nlohmann::json& report);  // "not recorded" without a verdict

std::string scenario_name(const nlohmann::json& report);  // scenario.name, else "unnamed run"
std::string plant_name(const nlohmann::json& report);     // rig.plant, else "unknown"
double wall_time_s(const nlohmann::json& report);         // verdict.wall_time_s, else 0

// The criteria that were judged and failed / not judged (empty when there are no criteria).
std::vector<nlohmann::json> failed_criteria(const nlohmann::json& report);
std::vector<nlohmann::json> unjudged_criteria(const nlohmann::json& report);

// "settle: max |angle from upright| 12.3 deg > 0.5 deg, first violation at t=2.340 s": the
// criterion's name, its measured figure against the limit with the unit, and the first violation.
std::string criterion_failure_line(const nlohmann::json& criterion);
// A number for people: up to 6 significant digits, "n/a" when not finite.
std::string format_figure(double value);

}  // namespace hil::rig
