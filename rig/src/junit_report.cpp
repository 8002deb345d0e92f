#include "hil/rig/junit_report.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>

#include "hil/rig/markup_escape.hpp"
#include "hil/rig/run_report_view.hpp"

namespace hil::rig {
namespace {

using nlohmann::json;

std::string attr(std::string_view s) {
  return attribute_escape(s);
}

// A name attribute never empty (the schema requires one), even when escaping dropped it all.
std::string name_attr(std::string_view s, std::string_view fallback) {
  const std::string escaped = attribute_escape(s);
  return escaped.empty() ? std::string(fallback) : escaped;
}

using Row = std::array<std::string, 7>;

Row criterion_text_row(const json& c) {
  const bool judged = bool_at(c, "judged");
  const double first_s = number_at(c, "first_violation_s", -1);
  return {
      string_at(c, "name", "unnamed"),
      string_at(c, "kind"),
      !judged ? "not judged" : (bool_at(c, "passed") ? "pass" : "FAIL"),
      format_figure(number_at(c, "measured")),
      format_figure(number_at(c, "limit")),
      string_at(c, "unit"),
      judged && std::isfinite(first_s) && first_s >= 0 ? fmt::format("t={:.3f} s", first_s) : "-"};
}

// The criteria as a fixed-width text table (column widths from the longest cell).
std::string criteria_text_table(const json& criteria) {
  std::vector<Row> rows = {
      {"criterion", "kind", "result", "measured", "limit", "unit", "first violation"}};
  for (const auto& c : criteria) rows.push_back(criterion_text_row(c));
  std::array<std::size_t, 7> width{};
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < row.size(); ++k) width[k] = std::max(width[k], row[k].size());
  }
  std::string s;
  for (const auto& row : rows) {
    std::string line = " ";
    for (std::size_t k = 0; k < row.size(); ++k) line += fmt::format(" {:<{}}", row[k], width[k]);
    line.erase(line.find_last_not_of(' ') + 1);
    s += line + "\n";
  }
  return s;
}

std::string hostname_now() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0) return "unknown";
  return name.data();
}

}  // namespace

JunitContext junit_context_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::array<char, 32> stamp{};
  std::strftime(stamp.data(), stamp.size(), "%Y-%m-%dT%H:%M:%S", &utc);
  return {stamp.data(), hostname_now()};
}

std::string run_summary_text(const json& r) {
  const auto& scenario = member(r, "scenario");
  std::string s = fmt::format("scenario: {} ({})\n", scenario_name(r),
                              string_at(scenario, "file", "file not recorded"));
  const std::string description = string_at(scenario, "description");
  if (!description.empty()) s += "  " + description + "\n";
  s += fmt::format("plant: {}\nverdict: {}: {}", plant_name(r), outcome_label(run_outcome(r)),
                   verdict_reason(r));
  const double wall_s = number_at(member(r, "verdict"), "wall_time_s");
  if (std::isfinite(wall_s)) s += fmt::format("; wall time {:.1f} s", wall_s);
  s += "\n";
  const auto& criteria = member(r, "criteria");
  if (!criteria.is_array()) return s + "criteria: not recorded\n";
  s += "criteria:\n" + criteria_text_table(criteria);
  std::string unjudged;
  for (const auto& c : unjudged_criteria(r)) {
    unjudged += (unjudged.empty() ? "" : ", ") + string_at(c, "name", "unnamed");
    const std::string why = string_at(c, "message");
    if (!why.empty()) unjudged += " (" + why + ")";
  }
  if (!unjudged.empty()) s += "not judged: " + unjudged + "\n";
  return s;
}

namespace {

// <failure> for a failed verdict, <error> for a run not judged, nothing for a pass.
std::string outcome_element(const json& r) {
  const RunOutcome o = run_outcome(r);
  if (o == RunOutcome::kPassed) return "";
  std::string message, kinds, detail;
  for (const auto& c : failed_criteria(r)) {
    const std::string line = criterion_failure_line(c);
    message += (message.empty() ? "" : "; ") + line;
    const std::string kind = string_at(c, "kind", "criterion");
    if (kinds.find(kind) == std::string::npos) kinds += (kinds.empty() ? "" : ",") + kind;
    detail += line + "\n";
    const std::string text = string_at(c, "message");
    if (!text.empty()) detail += "  " + text + "\n";
  }
  const std::string reason = verdict_reason(r);
  if (o == RunOutcome::kFailed) {
    if (message.empty()) message = reason;
    return fmt::format("      <failure message=\"{}\" type=\"{}\">{}</failure>\n", attr(message),
                       attr(kinds.empty() ? reason : kinds), markup_escape(detail));
  }
  const auto& code = member(member(r, "verdict"), "exit_code");
  std::string error = reason;
  if (code.is_number()) error += fmt::format(" (exit code {})", code.dump());
  if (!message.empty()) error += "; " + message;
  return fmt::format("      <error message=\"{}\" type=\"{}\">{}</error>\n", attr(error),
                     attr(reason), markup_escape(detail));
}

std::string testcase(const std::string& suite_name, const json& r) {
  return fmt::format(
      "    <testcase classname=\"{}\" name=\"{}\" time=\"{:.3f}\">\n{}"
      "      <system-out>{}</system-out>\n    </testcase>\n",
      attr(suite_name + "." + plant_name(r)), name_attr(scenario_name(r), "unnamed run"),
      wall_time_s(r), outcome_element(r), markup_escape(run_summary_text(r)));
}

}  // namespace

std::string junit_xml(const std::string& suite_name, const std::vector<json>& run_reports) {
  return junit_xml(suite_name, run_reports, junit_context_now());
}

std::string junit_xml(const std::string& suite_name, const std::vector<json>& run_reports,
                      const JunitContext& context) {
  std::size_t failures = 0, errors = 0;
  double time_s = 0;
  std::string cases;
  for (const auto& r : run_reports) {
    const RunOutcome o = run_outcome(r);
    failures += o == RunOutcome::kFailed ? 1 : 0;
    errors += o == RunOutcome::kNotJudged ? 1 : 0;
    time_s += wall_time_s(r);
    cases += testcase(suite_name, r);
  }
  // skipped is always 0: a run that could not be judged is an error, never silently skipped.
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += fmt::format(
      "<testsuites name=\"{0}\" tests=\"{1}\" failures=\"{2}\" errors=\"{3}\" time=\"{4:.3f}\">\n"
      "  <testsuite name=\"{0}\" tests=\"{1}\" failures=\"{2}\" errors=\"{3}\" skipped=\"0\" "
      "time=\"{4:.3f}\" timestamp=\"{5}\" hostname=\"{6}\">\n",
      name_attr(suite_name, "unnamed suite"), run_reports.size(), failures, errors, time_s,
      attr(context.timestamp), attr(context.hostname));
  return s + cases + "  </testsuite>\n</testsuites>\n";
}

}  // namespace hil::rig
