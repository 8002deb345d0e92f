#include "hil/rig/html_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "hil/rig/markup_escape.hpp"
#include "hil/rig/run_report_view.hpp"
#include "hil/rig/svg_plot.hpp"

namespace hil::rig {
namespace {

using nlohmann::json;

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; background: #ffffff;
       color: #111827; margin: 24px auto; max-width: 960px; padding: 0 16px; font-size: 14px;
       line-height: 1.4; }
h1 { font-size: 24px; margin: 0 0 4px; }
h2 { font-size: 18px; margin: 28px 0 8px; border-bottom: 1px solid #e5e7eb; padding-bottom: 4px; }
h3 { font-size: 14px; margin: 14px 0 6px; }
p.meta { color: #4b5563; margin: 2px 0; }
.banner { padding: 12px 16px; border-radius: 6px; font-size: 18px; font-weight: bold;
          margin: 16px 0; border: 1px solid; }
.banner.pass { background: #dcfce7; color: #14532d; border-color: #16a34a; }
.banner.fail { background: #fee2e2; color: #7f1d1d; border-color: #dc2626; }
.banner.other { background: #fef3c7; color: #78350f; border-color: #d97706; }
.banner small { font-weight: normal; font-size: 13px; display: block; margin-top: 2px; }
table { border-collapse: collapse; margin: 6px 0 12px; font-size: 13px; }
th, td { border: 1px solid #d1d5db; padding: 4px 8px; text-align: left; vertical-align: top; }
th { background: #f3f4f6; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.pass { color: #15803d; font-weight: bold; }
td.fail { color: #b91c1c; font-weight: bold; }
td.other { color: #b45309; font-weight: bold; }
td .desc { color: #6b7280; font-size: 12px; }
table.wide { width: 100%; }
.figures { display: flex; flex-wrap: wrap; gap: 0 24px; }
.missing { color: #6b7280; font-style: italic; }
svg.plot { display: block; margin: 8px 0; border: 1px solid #e5e7eb; }
)css";

std::string esc(std::string_view s) {
  return markup_escape(s);
}

std::string page_open(const std::string& title) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n",
      esc(title), kStyle);
}

std::string missing(const std::string& what) {
  return fmt::format("<p class=\"missing\">{}: not recorded</p>\n", esc(what));
}

std::string outcome_class(RunOutcome o) {
  return o == RunOutcome::kPassed ? "pass" : (o == RunOutcome::kFailed ? "fail" : "other");
}

// A JSON value in a table cell: numbers right-aligned, "not recorded" for null.
std::string value_cell(const json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) {
    return fmt::format("<td class=\"num\">{}</td>", v.dump());
  }
  if (v.is_number()) return fmt::format("<td class=\"num\">{}</td>", format_figure(as_number(v)));
  if (v.is_boolean()) return fmt::format("<td>{}</td>", v.get<bool>() ? "yes" : "no");
  if (v.is_string()) return fmt::format("<td>{}</td>", esc(v.get<std::string>()));
  if (v.is_null()) return "<td class=\"missing\">not recorded</td>";
  return fmt::format("<td>{}</td>", esc(v.dump()));
}

// A two-column table of `object`'s members listed in `rows` ({key, label}).
std::string figures_table(const std::string& title, const json& object,
                          const std::vector<std::pair<std::string, std::string>>& rows) {
  std::string s = fmt::format("<div><h3>{}</h3>\n", esc(title));
  if (!object.is_object()) return s + missing(title) + "</div>\n";
  s += "<table>\n";
  for (const auto& [key, label] : rows) {
    s += fmt::format("<tr><th>{}</th>{}</tr>\n", esc(label), value_cell(member(object, key)));
  }
  return s + "</table></div>\n";
}

std::string verdict_banner(const json& r) {
  const RunOutcome o = run_outcome(r);
  const auto& verdict = member(r, "verdict");
  std::string detail = verdict_reason(r);
  const auto& code = member(verdict, "exit_code");
  if (o == RunOutcome::kNotJudged && code.is_number()) {
    detail = fmt::format("{} (exit code {})", detail, code.dump());
  }
  if (o == RunOutcome::kFailed) {
    std::string names;
    for (const auto& c : failed_criteria(r)) {
      names += (names.empty() ? "" : ", ") + string_at(c, "name", "unnamed");
    }
    if (!names.empty()) detail += ": " + names;
  }
  const double wall_s = number_at(verdict, "wall_time_s");
  const std::string wall =
      std::isfinite(wall_s) ? fmt::format("; wall time {:.1f} s", wall_s) : std::string();
  return fmt::format("<div class=\"banner {}\">{}<small>{}{}</small></div>\n", outcome_class(o),
                     outcome_label(o), esc(detail), esc(wall));
}

std::string criterion_row(const json& c) {
  const bool judged = bool_at(c, "judged");
  const bool passed = bool_at(c, "passed");
  const std::string result = !judged ? "not judged" : (passed ? "pass" : "fail");
  const std::string cls = !judged ? "other" : (passed ? "pass" : "fail");
  const double first_s = number_at(c, "first_violation_s", -1);
  const std::string first =
      std::isfinite(first_s) && first_s >= 0 ? fmt::format("t={:.3f} s", first_s) : "none";
  std::string note = string_at(c, "description");
  const std::string message = string_at(c, "message");
  if (!message.empty()) note += (note.empty() ? "" : " — ") + message;
  return fmt::format(
      "<tr><td>{}<div class=\"desc\">{}</div></td><td>{}</td><td class=\"num\">{}</td>"
      "<td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td><td "
      "class=\"{}\">{}</td></tr>\n",
      esc(string_at(c, "name", "unnamed")), esc(note), esc(string_at(c, "kind")),
      format_figure(number_at(c, "measured")), format_figure(number_at(c, "limit")),
      esc(string_at(c, "unit")), judged ? first : "—", cls, result);
}

std::string criteria_section(const json& r) {
  std::string s = "<h2>Criteria</h2>\n";
  const auto& criteria = member(r, "criteria");
  if (!criteria.is_array()) return s + missing("criteria");
  if (criteria.empty()) return s + "<p class=\"missing\">no criteria</p>\n";
  s += "<table class=\"wide\">\n<tr><th>criterion</th><th>kind</th><th>measured</th><th>limit</th>"
       "<th>unit</th><th>first violation</th><th>result</th></tr>\n";
  for (const auto& c : criteria) s += criterion_row(c);
  return s + "</table>\n";
}

std::vector<svg::Marker> timeline_markers(const json& r) {
  std::vector<svg::Marker> out;
  const auto& timeline = member(r, "timeline");
  if (!timeline.is_array()) return out;
  for (const auto& e : timeline) {
    svg::Marker m;
    m.time_s = number_at(e, "time_s");
    m.end_s = number_at(e, "end_time_s", -1);
    m.label = fmt::format("{} {}", out.size() + 1, string_at(e, "kind", "event"));
    if (m.label.size() > 24) m.label = m.label.substr(0, 23) + "…";
    m.description = fmt::format("{} at t={} s on {}: {}", string_at(e, "kind", "event"),
                                format_figure(m.time_s), string_at(e, "target", "—"),
                                string_at(e, "description"));
    out.push_back(std::move(m));
  }
  return out;
}

// The dashed limits of the criteria measured in the judged quantity's unit; mirrored below zero
// when the trace swings both ways (a limit on |angle| bounds the signed angle on both sides).
std::vector<svg::Limit> judged_limits(const json& r, const std::string& unit, bool signed_trace) {
  std::vector<svg::Limit> out;
  const auto& criteria = member(r, "criteria");
  if (!criteria.is_array()) return out;
  for (const auto& c : criteria) {
    const double limit = number_at(c, "limit");
    if (string_at(c, "unit") != unit || !std::isfinite(limit)) continue;
    const std::string name = string_at(c, "name", "limit");
    const bool mirrored = signed_trace && limit > 0;
    out.push_back(
        {limit, fmt::format("{} {}{} {}", name, mirrored ? "±" : "", format_figure(limit), unit)});
    if (mirrored) out.push_back({-limit, ""});  // one label for the pair
  }
  return out;
}

std::string judged_plot(const json& r, const std::vector<double>& time_s,
                        const std::vector<svg::Marker>& markers) {
  const auto& judged = member(member(r, "trace"), "judged");
  if (!judged.is_object()) return missing("judged quantity trace");
  svg::LinePlot p;
  const std::string name = string_at(judged, "name", "judged quantity");
  const std::string unit = string_at(judged, "unit");
  p.title = "Judged quantity: " + name;
  p.y_label = unit.empty() ? name : fmt::format("{} ({})", name, unit);
  p.x = time_s;
  p.series.push_back({name, numbers_of(member(judged, "values")), "#2563eb"});
  const bool signed_trace =
      std::any_of(p.series[0].y.begin(), p.series[0].y.end(), [](double v) { return v < 0; });
  p.limits = judged_limits(r, unit, signed_trace);
  p.markers = markers;
  return svg::line_plot(p);
}

// names[i] with values[i]: the duty channels or the state components.
std::vector<svg::Series> named_series(const json& group) {
  std::vector<svg::Series> out;
  const auto& names = member(group, "names");
  const auto& values = member(group, "values");
  if (!values.is_array()) return out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::string name = names.is_array() && i < names.size() && names[i].is_string()
                           ? names[i].get<std::string>()
                           : fmt::format("channel {}", i + 1);
    out.push_back({std::move(name), numbers_of(values[i]), ""});
  }
  return out;
}

std::string trace_plots(const json& r) {
  std::string s = "<h2>Trace</h2>\n";
  const auto& trace = member(r, "trace");
  if (!trace.is_object()) return s + missing("trace");
  const std::vector<double> time_s = numbers_of(member(trace, "time_s"));
  const auto markers = timeline_markers(r);
  s += judged_plot(r, time_s, markers);
  if (!member(trace, "duty").is_object()) {
    s += missing("duty trace");
  } else {
    svg::LinePlot p;
    p.title = "Duty per channel";
    p.y_label = "duty";
    p.x = time_s;
    p.series = named_series(member(trace, "duty"));
    p.markers = markers;
    s += svg::line_plot(p);
  }
  if (!member(trace, "state").is_object()) return s + missing("state trace");
  for (auto& series : named_series(member(trace, "state"))) {
    svg::LinePlot p;
    p.title = "State: " + series.label;
    p.y_label = series.label;
    p.x = time_s;
    p.height_px = 180;
    p.series.push_back(std::move(series));
    p.markers = markers;
    s += svg::line_plot(p);
  }
  return s;
}

std::string histogram_svg(const json& h, const std::string& title) {
  svg::HistogramPlot p;
  const auto& count = member(h, "count");
  p.title = fmt::format("{} ({} samples)", title, count.is_number() ? count.dump() : "?");
  p.x_label = "latency (µs, log scale)";
  const auto& buckets = member(h, "buckets");
  if (buckets.is_array()) {
    for (const auto& b : buckets) {
      p.bars.push_back({number_at(b, "lo_us"), number_at(b, "hi_us"), number_at(b, "n")});
    }
  }
  return svg::histogram_plot(p);
}

std::string histogram_plots(const json& r) {
  std::string s = "<h2>Latency histograms</h2>\n";
  const auto& histograms = member(r, "histograms");
  const std::pair<const char*, const char*> kinds[] = {
      {"dut_latency", "DUT latency (sensor frame to the answer)"},
      {"dut_period", "DUT period (between actuator frames)"},
      {"wakeup_latency", "Loop wake-up latency"}};
  for (const auto& [key, title] : kinds) {
    const auto& h = member(histograms, key);
    s += h.is_object() ? histogram_svg(h, title) : missing(title);
  }
  return s;
}

std::string run_info(const json& r) {
  const auto& scenario = member(r, "scenario");
  const auto& rig = member(r, "rig");
  std::string s = fmt::format("<h1>{}</h1>\n", esc(scenario_name(r)));
  if (scenario.is_object()) {
    s += fmt::format("<p class=\"meta\">{}</p>\n<p class=\"meta\">scenario file: {}</p>\n",
                     esc(string_at(scenario, "description")),
                     esc(string_at(scenario, "file", "not recorded")));
  } else {
    s += missing("scenario");
  }
  if (rig.is_object()) {
    s += fmt::format(
        "<p class=\"meta\">rig {}, plant {} ({}), link {} {}; {} s at {} Hz; "
        "real-time {}</p>\n",
        esc(string_at(rig, "name", "?")), esc(plant_name(r)),
        esc(string_at(rig, "plant_config", "default")), esc(string_at(rig, "link")),
        esc(string_at(rig, "link_path")), format_figure(number_at(rig, "duration_s")),
        format_figure(number_at(rig, "loop_rate_hz")),
        bool_at(rig, "rt_fully_granted") ? "fully granted" : "NOT fully granted");
  }
  return s;
}

std::string latency_rows_table(const std::string& title, const json& h) {
  return figures_table(title, h,
                       {{"count", "samples"},
                        {"min_us", "min (µs)"},
                        {"mean_us", "mean (µs)"},
                        {"p50_us", "p50 (µs)"},
                        {"p99_us", "p99 (µs)"},
                        {"p999_us", "p99.9 (µs)"},
                        {"max_us", "max (µs)"}});
}

std::string rig_figures(const json& r) {
  std::string s = "<h2>Rig figures</h2>\n<div class=\"figures\">\n";
  const auto& loop = member(r, "loop");
  s += figures_table("Loop", loop,
                     {{"cycles", "cycles"},
                      {"overruns", "overruns"},
                      {"skipped_periods", "skipped periods"},
                      {"plant_steps", "plant steps"}});
  s += latency_rows_table("Loop wake-up latency", member(loop, "wakeup_latency"));
  s += latency_rows_table("Loop exec time", member(loop, "exec_time"));
  s += figures_table("Link", member(r, "link"),
                     {{"frames_sent", "frames sent"},
                      {"frames_received", "frames received"},
                      {"frames_bad", "frames bad"},
                      {"crc_errors", "CRC errors"},
                      {"tx_dropped", "tx dropped"},
                      {"hangups", "hang-ups"},
                      {"reconnects", "reconnects"},
                      {"bytes_sent", "bytes sent"},
                      {"bytes_received", "bytes received"}});
  const auto& dut = member(r, "dut_latency");
  s += latency_rows_table("DUT latency", dut);
  s += figures_table("DUT frames", dut,
                     {{"sensor_frames_sent", "sensor frames sent"},
                      {"actuator_frames", "actuator frames"},
                      {"unmatched_actuator_frames", "unmatched answers"},
                      {"stale_answers", "stale answers"},
                      {"heartbeats_received", "heartbeats"}});
  s += figures_table("Telemetry", member(r, "telemetry"),
                     {{"enabled", "enabled"},
                      {"pushed", "pushed"},
                      {"queue_drops", "queue drops"},
                      {"published", "published"},
                      {"publish_errors", "publish errors"}});
  return s + "</div>\n";
}

std::string timeline_table(const json& r) {
  std::string s = "<h3>Scenario timeline</h3>\n";
  const auto& timeline = member(r, "timeline");
  if (!timeline.is_array()) return s + missing("timeline");
  if (timeline.empty()) return s + "<p class=\"missing\">no timeline events</p>\n";
  s += "<table class=\"wide\">\n<tr><th>#</th><th>time (s)</th><th>end (s)</th><th>kind</th>"
       "<th>target</th><th>description</th></tr>\n";
  std::size_t i = 0;
  for (const auto& e : timeline) {
    const double end_s = number_at(e, "end_time_s", -1);
    s += fmt::format(
        "<tr><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}"
        "</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        ++i, format_figure(number_at(e, "time_s")), end_s >= 0 ? format_figure(end_s) : "—",
        esc(string_at(e, "kind")), esc(string_at(e, "target")), esc(string_at(e, "description")));
  }
  return s + "</table>\n";
}

std::string rig_events_table(const json& r) {
  std::string s = "<h3>Rig events</h3>\n";
  const auto& events = member(r, "events");
  if (!events.is_array()) return s + missing("rig events");
  if (events.empty()) return s + "<p class=\"missing\">no rig events</p>\n";
  s += "<table class=\"wide\">\n<tr><th>plant time (s)</th><th>kind</th><th>duration (ms)</th>"
       "<th>description</th></tr>\n";
  for (const auto& e : events) {
    const double ms = number_at(e, "value_ms", 0);
    s += fmt::format(
        "<tr><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td><td>{}</td>"
        "</tr>\n",
        format_figure(number_at(e, "sim_time_s")), esc(string_at(e, "kind")),
        ms > 0 ? format_figure(ms) : "—", esc(string_at(e, "description")));
  }
  s += "</table>\n";
  const double not_listed = number_at(r, "events_not_listed", 0);
  if (not_listed > 0) {
    s += fmt::format("<p class=\"meta\">{} further events not listed</p>\n",
                     format_figure(not_listed));
  }
  return s;
}

}  // namespace

std::string html_run_report(const json& r) {
  std::string s =
      page_open(fmt::format("{} — {}", scenario_name(r), outcome_label(run_outcome(r))));
  s += run_info(r);
  s += verdict_banner(r);
  s += criteria_section(r);
  s += trace_plots(r);
  s += histogram_plots(r);
  s += rig_figures(r);
  s += "<h2>Events</h2>\n" + timeline_table(r) + rig_events_table(r);
  return s + "</body>\n</html>\n";
}

namespace {

std::string suite_row(std::size_t i, const json& r, const std::string& href) {
  const RunOutcome o = run_outcome(r);
  std::string failed;
  for (const auto& c : failed_criteria(r)) {
    failed += (failed.empty() ? "" : ", ") + string_at(c, "name", "unnamed");
  }
  if (o == RunOutcome::kNotJudged) failed = verdict_reason(r);
  const std::string link =
      href.empty() ? std::string("—")
                   : fmt::format("<a href=\"{}\">run report</a>", attribute_escape(href));
  return fmt::format(
      "<tr><td class=\"num\">{}</td><td>{}</td><td>{}</td><td class=\"{}\">{}</td>"
      "<td>{}</td><td class=\"num\">{:.1f}</td><td>{}</td></tr>\n",
      i + 1, esc(scenario_name(r)), esc(plant_name(r)), outcome_class(o), outcome_label(o),
      esc(failed.empty() ? "—" : failed), wall_time_s(r), link);
}

}  // namespace

std::string html_suite_report(const std::string& suite_name, const std::vector<json>& run_reports,
                              const std::vector<std::string>& run_report_hrefs) {
  std::size_t passed = 0, failed = 0, other = 0;
  double wall_s = 0;
  std::string rows;
  for (std::size_t i = 0; i < run_reports.size(); ++i) {
    const RunOutcome o = run_outcome(run_reports[i]);
    (o == RunOutcome::kPassed ? passed : (o == RunOutcome::kFailed ? failed : other)) += 1;
    wall_s += wall_time_s(run_reports[i]);
    rows += suite_row(i, run_reports[i], i < run_report_hrefs.size() ? run_report_hrefs[i] : "");
  }
  const bool all_passed = passed == run_reports.size() && !run_reports.empty();
  const char* cls = all_passed ? "pass" : (failed > 0 ? "fail" : "other");
  std::string s = page_open("Suite " + suite_name);
  s += fmt::format("<h1>Suite {}</h1>\n", esc(suite_name));
  s += fmt::format(
      "<div class=\"banner {}\">{} of {} runs passed<small>{} failed, {} not judged; "
      "wall time {:.1f} s</small></div>\n",
      cls, passed, run_reports.size(), failed, other, wall_s);
  s += "<h2>Runs</h2>\n";
  if (run_reports.empty()) return s + "<p class=\"missing\">no runs</p>\n</body>\n</html>\n";
  s += "<table class=\"wide\">\n<tr><th>#</th><th>scenario</th><th>plant</th><th>verdict</th>"
       "<th>failed criteria / reason</th><th>wall time (s)</th><th>report</th></tr>\n";
  s += rows;
  s += fmt::format(
      "<tr><th colspan=\"3\">total: {} runs</th><th>{} pass, {} fail, {} error</th>"
      "<th></th><td class=\"num\">{:.1f}</td><th></th></tr>\n</table>\n",
      run_reports.size(), passed, failed, other, wall_s);
  return s + "</body>\n</html>\n";
}

}  // namespace hil::rig
