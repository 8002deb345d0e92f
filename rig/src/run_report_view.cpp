#include "hil/rig/run_report_view.hpp"

#include <fmt/format.h>

#include <cmath>

namespace hil::rig {

const nlohmann::json& member(const nlohmann::json& j, std::string_view key) {
  static const nlohmann::json kNull;
  if (!j.is_object()) return kNull;
  const auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

double as_number(const nlohmann::json& value) {
  return value.is_number() ? value.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

double number_at(const nlohmann::json& j, std::string_view key, double fallback) {
  const auto& v = member(j, key);
  return v.is_number() ? v.get<double>() : fallback;
}

std::string string_at(const nlohmann::json& j, std::string_view key, std::string_view fallback) {
  const auto& v = member(j, key);
  return v.is_string() ? v.get<std::string>() : std::string(fallback);
}

bool bool_at(const nlohmann::json& j, std::string_view key, bool fallback) {
  const auto& v = member(j, key);
  return v.is_boolean() ? v.get<bool>() : fallback;
}

std::vector<double> numbers_of(const nlohmann::json& array) {
  std::vector<double> out;
  if (!array.is_array()) return out;
  out.reserve(array.size());
  for (const auto& v : array) out.push_back(as_number(v));
  return out;
}

RunOutcome run_outcome(const nlohmann::json& report) {
  const auto& verdict = member(report, "verdict");
  const auto& code = member(verdict, "exit_code");
  if (code.is_number_integer()) {
    const auto c = code.get<long long>();
    if (c == 0) return RunOutcome::kPassed;
    if (c == 1) return RunOutcome::kFailed;
    return RunOutcome::kNotJudged;
  }
  return RunOutcome::kNotJudged;  // no verdict: nothing says the run was judged
}

std::string outcome_label(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::kPassed:
      return "PASS";
    case RunOutcome::kFailed:
      return "FAIL";
    case RunOutcome::kNotJudged:
      break;
  }
  return "ERROR";
}

std::string verdict_reason(const nlohmann::json& report) {
  const auto& verdict = member(report, "verdict");
  if (!verdict.is_object()) return "verdict not recorded";
  return string_at(verdict, "reason", "no reason recorded");
}

std::string scenario_name(const nlohmann::json& report) {
  const std::string name = string_at(member(report, "scenario"), "name");
  return name.empty() ? "unnamed run" : name;
}

std::string plant_name(const nlohmann::json& report) {
  return string_at(member(report, "rig"), "plant", "unknown");
}

double wall_time_s(const nlohmann::json& report) {
  const double t = number_at(member(report, "verdict"), "wall_time_s", 0.0);
  return std::isfinite(t) && t > 0 ? t : 0.0;
}

namespace {
std::vector<nlohmann::json> criteria_where(const nlohmann::json& report, bool judged, bool passed) {
  std::vector<nlohmann::json> out;
  const auto& criteria = member(report, "criteria");
  if (!criteria.is_array()) return out;
  for (const auto& c : criteria) {
    if (!c.is_object() || bool_at(c, "judged") != judged) continue;
    if (judged && bool_at(c, "passed") != passed) continue;
    out.push_back(c);
  }
  return out;
}
}  // namespace

std::vector<nlohmann::json> failed_criteria(const nlohmann::json& report) {
  return criteria_where(report, true, false);
}

std::vector<nlohmann::json> unjudged_criteria(const nlohmann::json& report) {
  return criteria_where(report, false, false);
}

std::string format_figure(double value) {
  if (!std::isfinite(value)) return "n/a";
  return fmt::format("{:.6g}", value + 0.0);  // + 0.0: no "-0"
}

std::string criterion_failure_line(const nlohmann::json& c) {
  const std::string name = string_at(c, "name", "unnamed criterion");
  const std::string unit = string_at(c, "unit");
  const std::string with_unit = unit.empty() ? "" : " " + unit;
  const double measured = number_at(c, "measured");
  const double limit = number_at(c, "limit");
  // A failed criterion's figure lies past its limit: the side it lies on says which limit it was.
  const char* relation = measured > limit ? ">" : (measured < limit ? "<" : "vs");
  const std::string quantity = string_at(c, "quantity");
  // "max |angle| 12.3 deg > 0.5 deg" when the criterion names its quantity, else
  // "measured 12.3 deg > limit 0.5 deg".
  std::string line =
      fmt::format("{}: {} {}{} {} {}{}{}", name, quantity.empty() ? "measured" : quantity,
                  format_figure(measured), with_unit, relation, quantity.empty() ? "limit " : "",
                  format_figure(limit), with_unit);
  const double first_s = number_at(c, "first_violation_s", -1.0);
  if (std::isfinite(first_s) && first_s >= 0) {
    line += fmt::format(", first violation at t={:.3f} s", first_s);
  }
  return line;
}

}  // namespace hil::rig
