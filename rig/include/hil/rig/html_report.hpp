#pragma once
// The validation campaign's HTML reports: one page per run (verdict, criteria, plots of the trace
// and the latency histograms, the rig's figures, the events) and one page per suite (the runs and
// the totals). Self-contained: inline CSS and SVG, no script, nothing fetched. The caller writes
// the strings (rt::OutputFile).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hil::rig {

// `run_report`: make_report's JSON plus the scenario engine's keys (scenario, verdict, criteria,
// timeline, trace, histograms); any of them may be missing ("not recorded" on the page).
std::string html_run_report(const nlohmann::json& run_report);

// run_report_hrefs[i] links run i's page (relative paths work offline); a missing or empty href
// leaves the run without a link.
std::string html_suite_report(const std::string& suite_name,
                              const std::vector<nlohmann::json>& run_reports,
                              const std::vector<std::string>& run_report_hrefs);

}  // namespace hil::rig
