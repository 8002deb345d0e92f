#pragma once
// `hil-rig test SUITE...`: runs scenario files (or every *.toml under folders) one after the
// other, each as its own `hil-rig --scenario` process, and writes the suite's reports: one JSON
// per run, suite.json, junit.xml and HTML (docs/scenarios.md, "Suites").
#include <string>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace hil::rig {

struct SuiteOptions {
  std::vector<std::string> inputs;  // scenario files and folders
  std::string out_dir = "hil-test-report";
  std::string name;  // default: the first input's name
  // Given on the command line, these replace each scenario's DUT (one suite, hil-fw or a board).
  std::string dut_cmd, link, device, can_iface;
  std::string dds_config;
  bool telemetry = false;  // DDS telemetry off by default: a suite's runs need no monitor
  int cpu = -1;
  // > 0: every run's sensor frame rate (an emulated board's UART is slower than the wire); 0: the
  // rig's default.
  double sensor_rate_hz = 0;
};

CLI::App* add_suite_command(CLI::App& app, SuiteOptions& options);
// The suite's exit code: 0 when every scenario passed; else the most severe run's (130
// interrupted, 6 rig error, 5 a DUT never answered, 1 a criterion failed, 3 nothing judged);
// 2 when a scenario file or the output folder is refused (nothing is run).
int suite_main(const SuiteOptions& options);

// The scenario files the inputs name, in order (folders: their *.toml, sorted, recursively).
// Throws std::runtime_error naming a missing input or an empty folder.
std::vector<std::string> expand_suite_inputs(const std::vector<std::string>& inputs);

}  // namespace hil::rig
