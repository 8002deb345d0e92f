#pragma once
// A validation campaign's run reports as one JUnit XML file, the format Jenkins and GitLab read
// (tests/rig/data/junit.xsd): one <testsuite>, one <testcase> per run; a failed verdict is a
// <failure> naming every failed criterion with its figure, limit and first violation; a run that
// could not be judged (verdict exit code other than 0 and 1, or no verdict) is an <error>;
// <system-out> holds the criteria as a text table and the criteria that were not judged.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hil::rig {

struct JunitContext {
  std::string timestamp;  // ISO 8601 without zone, "2024-05-01T12:00:00" (UTC)
  std::string hostname;
};
JunitContext junit_context_now();  // the current UTC time and gethostname()

std::string junit_xml(const std::string& suite_name,
                      const std::vector<nlohmann::json>& run_reports);
std::string junit_xml(const std::string& suite_name, const std::vector<nlohmann::json>& run_reports,
                      const JunitContext& context);

// The run's summary for people: scenario, verdict and the criteria table as text.
std::string run_summary_text(const nlohmann::json& run_report);

}  // namespace hil::rig
