#include "hil/rig/suite_runner.hpp"

#include <csignal>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "hil/rig/html_report.hpp"
#include "hil/rig/junit_report.hpp"
#include "hil/rig/scenario.hpp"
#include "hil/rt/child_process.hpp"
#include "hil/rt/cli_parse.hpp"
#include "hil/rt/clock.hpp"
#include "hil/rt/config_error.hpp"
#include "hil/rt/exit_codes.hpp"
#include "hil/rt/stop_signals.hpp"

namespace fs = std::filesystem;

namespace hil::rig {
namespace {

// Marks a folder this program wrote: only such a folder (or an empty or new one) is written to.
constexpr const char* kMarker = ".hil-test-report";

void prepare_out_dir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec) && !fs::exists(fs::path(dir) / kMarker)) {
    throw std::runtime_error("--out " + dir +
                             ": the folder holds files this program did not write; give a new "
                             "or empty folder (or one a previous `hil-rig test` wrote)");
  }
  fs::create_directories(dir);
  std::ofstream(fs::path(dir) / kMarker) << "written by hil-rig test\n";
}

std::vector<std::string> rig_argv(const SuiteOptions& o, const std::string& file,
                                  const std::string& report, std::size_t index) {
  std::vector<std::string> argv = {fs::read_symlink("/proc/self/exe").string(),
                                   "--scenario",
                                   file,
                                   "--report-json",
                                   report,
                                   "--rig-name",
                                   fmt::format("suite-{}-{}", ::getpid(), index)};
  const auto pass = [&](const char* option, const std::string& value) {
    if (value.empty()) return;
    argv.emplace_back(option);
    argv.push_back(value);
  };
  pass("--dut-cmd", o.dut_cmd);
  pass("--link", o.link);
  pass("--device", o.device);
  pass("--can-iface", o.can_iface);
  pass("--dds-config", o.dds_config);
  if (o.cpu >= 0) pass("--cpu", std::to_string(o.cpu));
  if (o.sensor_rate_hz > 0) pass("--sensor-rate-hz", fmt::format("{}", o.sensor_rate_hz));
  if (!o.telemetry) argv.emplace_back("--no-telemetry");
  return argv;
}

// Runs one scenario process to its end (or the suite's stop). Its report, or one made up from
// its exit code when it wrote none (refused at start-up, crashed).
nlohmann::json run_one(const SuiteOptions& o, const Scenario& s, std::size_t index,
                       rt::StopSignals& stop, bool& interrupted) {
  const std::string base = fmt::format("{:02}-{}", index + 1, s.name);
  const fs::path report = fs::path(o.out_dir) / (base + ".json");
  const fs::path log = fs::path(o.out_dir) / (base + ".log");
  fs::remove(report);  // ours from an earlier suite run (prepare_out_dir checked the folder)
  rt::ChildSpec spec;
  spec.argv = rig_argv(o, s.file, report.string(), index);
  spec.output_path = log.string();
  spec.keep_ambient_capabilities = true;  // it is the rig; it drops them for its DUT
  const int64_t t0 = rt::monotonic_ns();
  rt::ChildProcess child(spec);
  const auto limit = std::chrono::seconds(static_cast<int64_t>(s.duration_s.value_or(10) * 3 + 60));
  std::optional<int> rc;
  while (!(rc = child.wait(std::chrono::milliseconds(100)))) {
    if (stop.requested() && !interrupted) {
      interrupted = true;
      child.signal(SIGINT);  // the run writes its report and ends with 130
    }
    if (std::chrono::nanoseconds(rt::monotonic_ns() - t0) > limit) {
      child.stop(std::chrono::seconds(5));
      rc = rt::kExitRuntimeError;
      break;
    }
  }
  nlohmann::json r;
  if (std::ifstream in(report); in) {
    try {
      in >> r;
    } catch (const std::exception&) {
      r = nlohmann::json();
    }
  }
  if (!r.is_object() || !r.contains("verdict")) {
    r = {{"scenario", {{"name", s.name}, {"file", s.file}, {"description", s.description}}},
         {"rig", {{"plant", s.plant}}},
         {"verdict",
          {{"passed", false},
           {"exit_code", *rc == 0 ? rt::kExitRuntimeError : *rc},
           {"reason", *rc == rt::kExitUsage ? "configuration error" : "rig error"},
           {"detail", fmt::format("hil-rig ended with exit {} and wrote no report; see {}", *rc,
                                  log.string())}}}};
  }
  r["verdict"]["wall_time_s"] = static_cast<double>(rt::monotonic_ns() - t0) / 1e9;
  r["verdict"]["log"] = log.filename().string();
  r["report_file"] = report.filename().string();
  return r;
}

int severity(int code) {
  switch (code) {
    case rt::kExitOk:
      return 0;
    case rt::kExitNotJudged:
      return 1;
    case rt::kExitFailed:
      return 2;
    case rt::kExitPeerMissing:
      return 3;
    case rt::kExitUsage:
    case rt::kExitRtRefused:
    case rt::kExitRuntimeError:
      return 4;
    case rt::kExitInterrupted:
      return 5;
    default:
      return 4;
  }
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void write_suite_reports(const SuiteOptions& o, const std::string& name,
                         std::vector<nlohmann::json>& runs) {
  std::vector<std::string> hrefs;
  for (auto& r : runs) {
    const std::string html =
        fs::path(r["report_file"].get<std::string>()).stem().string() + ".html";
    write_text(fs::path(o.out_dir) / html, html_run_report(r));
    hrefs.push_back(html);
  }
  write_text(fs::path(o.out_dir) / "junit.xml", junit_xml(name, runs));
  write_text(fs::path(o.out_dir) / "index.html", html_suite_report(name, runs, hrefs));
  nlohmann::json summary = {{"name", name}, {"runs", nlohmann::json::array()}};
  int passed = 0;
  for (const auto& r : runs) {
    passed += r["verdict"]["exit_code"].get<int>() == 0 ? 1 : 0;
    summary["runs"].push_back({{"scenario", r["scenario"]["name"]},
                               {"file", r["scenario"]["file"]},
                               {"report", r["report_file"]},
                               {"verdict", r["verdict"]}});
  }
  summary["passed"] = passed;
  summary["total"] = runs.size();
  write_text(fs::path(o.out_dir) / "suite.json", summary.dump(2) + "\n");
}

}  // namespace

std::vector<std::string> expand_suite_inputs(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    if (fs::is_regular_file(in)) {
      files.push_back(in);
      continue;
    }
    if (!fs::is_directory(in)) throw std::runtime_error(in + ": no such scenario file or folder");
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(in)) {
      if (e.is_regular_file() && e.path().extension() == ".toml")
        found.push_back(e.path().string());
    }
    if (found.empty()) throw std::runtime_error(in + ": no *.toml scenario in this folder");
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

CLI::App* add_suite_command(CLI::App& app, SuiteOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "test", "run scenario files (or folders of them) as one suite; write JSON, JUnit and HTML");
  cmd->option_defaults()->always_capture_default();
  cmd->add_option("suite", o.inputs, "scenario files and folders")->required();
  cmd->add_option("--out", o.out_dir, "folder for the reports (new, empty, or an earlier suite's)");
  cmd->add_option("--name", o.name, "suite name in the reports (default: the first input's)");
  cmd->add_option("--dut-cmd", o.dut_cmd, "replaces every scenario's DUT command");
  cmd->add_option("--link", o.link, "replaces every scenario's link: pty, serial or can")
      ->check(CLI::IsMember({"pty", "serial", "can"}));
  cmd->add_option("--device", o.device, "--link serial: the tty of the board");
  cmd->add_option("--can-iface", o.can_iface, "--link can: the SocketCAN interface");
  cmd->add_option("--dds-config", o.dds_config, "Cyclone DDS XML for the runs' telemetry");
  cmd->add_flag("--telemetry", o.telemetry, "publish each run's telemetry over DDS");
  cmd->add_option("--cpu", o.cpu, "pin each run's loop thread to this CPU (-1 = no pinning)")
      ->check(CLI::Range(-1, 1023));
  cmd->add_option("--sensor-rate-hz", o.sensor_rate_hz,
                  "every run's sensor frame rate, Hz (0 = hil-rig's default; hil-mcu --board "
                  "mps2-an386 needs 200 or less, its emulated UART is slow)")
      ->check(hil::rt::finite_range(0, 1e6));
  return cmd;
}

int suite_main(const SuiteOptions& o) {
  rt::StopSignals stop;
  std::vector<Scenario> scenarios;
  try {
    for (const std::string& f : expand_suite_inputs(o.inputs))
      scenarios.push_back(load_scenario(f));
    prepare_out_dir(o.out_dir);
  } catch (const std::exception& e) {
    std::cerr << "hil-rig test: " << e.what() << "\n";  // every file checked: nothing has run
    return rt::kExitUsage;
  }
  const std::string name = !o.name.empty() ? o.name : fs::path(o.inputs.front()).stem().string();
  std::vector<nlohmann::json> runs;
  bool interrupted = false;
  int worst = rt::kExitOk;
  for (std::size_t i = 0; i < scenarios.size() && !interrupted; ++i) {
    std::cout << fmt::format("[{}/{}] {} ...", i + 1, scenarios.size(), scenarios[i].name)
              << std::flush;
    runs.push_back(run_one(o, scenarios[i], i, stop, interrupted));
    const auto& v = runs.back()["verdict"];
    const int code = v["exit_code"].get<int>();
    std::cout << fmt::format(" {} ({}, exit {}, {:.1f} s)\n", code == 0 ? "PASS" : "FAIL",
                             v["reason"].get<std::string>(), code, v["wall_time_s"].get<double>());
    if (code != 0) std::cout << "      " << v["detail"].get<std::string>() << "\n";
    if (severity(code) > severity(worst)) worst = code;
  }
  if (interrupted) worst = rt::kExitInterrupted;
  write_suite_reports(o, name, runs);
  int passed = 0;
  for (const auto& r : runs) passed += r["verdict"]["exit_code"].get<int>() == 0 ? 1 : 0;
  std::cout << fmt::format(
      "suite {}: {} of {} scenarios passed{}; reports in {}/ (index.html, "
      "junit.xml, suite.json)\n",
      name, passed, scenarios.size(), interrupted ? " (interrupted)" : "", o.out_dir);
  return worst;
}

}  // namespace hil::rig
