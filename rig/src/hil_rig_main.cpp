// hil-rig: the real-time process. Emulates a plant, talks to the DUT over a serial link or CAN,
// publishes telemetry over DDS and prints what the run showed. The work is in RigApp; this file
// parses the options, opens the outputs and turns the outcome into the exit code.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include "hil/rig/bench_timing.hpp"
#include "hil/rig/can_report.hpp"
#include "hil/rig/link_selftest_cli.hpp"
#include "hil/rig/rig_app.hpp"
#include "hil/rig/rig_options.hpp"
#include "hil/rig/rig_report.hpp"
#include "hil/rig/run_trace.hpp"
#include "hil/rig/scenario.hpp"
#include "hil/rig/suite_runner.hpp"
#include "hil/rig/verdict.hpp"
#include "hil/rt/exit_codes.hpp"
#include "hil/rt/exit_for_exception.hpp"
#include "hil/rt/output_file.hpp"
#include "hil/rt/toml_config.hpp"

namespace {

// CLI11 reads --config as INI-like TOML and takes a string with no closing quote as the rest of the
// line; toml++ reads the file first, so a syntax error stops the rig naming file, line and column.
// Empty when there is no --config or the file is valid TOML.
std::string config_syntax_error(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string file;
    if (arg == "--config" && i + 1 < argc) file = argv[i + 1];
    if (arg.rfind("--config=", 0) == 0) file = arg.substr(9);
    if (file.empty()) continue;
    try {
      (void)hil::rt::config::parse_file(file);
    } catch (const hil::rt::ConfigError& e) {
      return e.what();
    }
  }
  return "";
}

// The verdict line: what a person reads last, and what the exit code says.
void print_verdict(const hil::rig::Verdict& v, const nlohmann::json& report) {
  std::string text = "  verdict     : " + std::string(v.passed() ? "PASS" : "FAIL") + " (" +
                     v.reason + ", exit " + std::to_string(v.exit_code) + "): " + v.detail + "\n";
  for (const auto& c : report.value("criteria", nlohmann::json::array())) {
    const char* mark = c["passed"].is_null()     ? "not judged"
                       : c["passed"].get<bool>() ? "pass"
                                                 : "FAIL";
    text += "  criterion   : " + c["name"].get<std::string>() + " " + mark + ": " +
            c["message"].get<std::string>() + "\n";
  }
  std::cout << text << std::flush;
}

int run(const hil::rig::RigOptions& opt, std::optional<hil::rig::Scenario> scenario) {
  // Before any thread: threads inherit the blocked mask; only the main thread takes the signals.
  hil::rt::StopSignals stop;
  // Outputs first: a bad path stops the rig before it starts (exit 2), not after the run.
  hil::rt::OutputFile report_json("--report-json", opt.report_json);
  hil::rt::OutputFile histogram("--histogram-file", opt.histogram_file);
  hil::rt::OutputFile trace_csv("--trace-csv", opt.trace_csv);
  hil::rig::RigApp app(opt, stop, std::move(scenario));
  if (const auto refused = app.start()) {
    spdlog::error("{}", refused->message);
    return refused->exit_code;
  }
  const hil::rig::RunEnd end = app.wait();
  nlohmann::json report = app.stop(end);
  hil::rig::RunEndFacts facts;
  facts.interrupted = end == hil::rig::RunEnd::kInterrupted;
  facts.timed_out = end == hil::rig::RunEnd::kTimedOut;
  facts.open_ended = opt.duration_s == 0;
  const hil::rig::Verdict verdict = hil::rig::decide_verdict(report, facts);
  report["verdict"] = hil::rig::to_json(verdict);
  if (!opt.quiet) {
    if (report.contains("can")) std::cout << hil::rig::can_report_text(report["can"]);
    std::cout << hil::rig::report_to_text(report) << std::flush;
    print_verdict(verdict, report);
  }
  if (histogram.is_open()) {
    app.write_histogram(histogram.stream());
    histogram.close();
  }
  if (report_json.is_open()) {
    report_json.stream() << report.dump(2) << "\n";
    report_json.close();
  }
  if (trace_csv.is_open()) {
    hil::rig::write_trace_csv(report["trace"], trace_csv.stream());
    trace_csv.close();
  }
  if (const auto n = report["dut_plant"]["short_actuator_frames"].get<uint64_t>(); n > 0) {
    spdlog::warn(
        "{} actuator frames carried fewer than the plant's {} channels (the missing ones "
        "were driven at 0)",
        n, report["dut_plant"]["actuator_channels"].get<std::size_t>());
  }
  if (!verdict.passed()) spdlog::error("run {}: {}", verdict.reason, verdict.detail);
  return verdict.exit_code;
}

}  // namespace

// hil-rig's own directory first on PATH, before any thread exists (setenv is not thread-safe):
// a scenario's DUT command "hil-fw ..." is then the hil-fw installed or built beside this hil-rig,
// not whichever one the caller's PATH finds first.
static void put_own_directory_first_on_path() {
  std::error_code ec;
  const auto exe_dir = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  if (ec || exe_dir.empty()) return;
  const char* path = std::getenv("PATH");
  const std::string joined = exe_dir.string() + ":" + (path != nullptr ? path : "/usr/bin:/bin");
  ::setenv("PATH", joined.c_str(), 1);
}

int main(int argc, char** argv) {
  put_own_directory_first_on_path();
  CLI::App app{"hil-rig: real-time plant emulator for hardware-in-the-loop tests"};
  app.footer(hil::rt::exit_code_table());
  hil::rig::RigOptions opt;
  hil::rig::add_rig_options(app, opt);
  hil::rig::BenchTimingOptions bench;
  CLI::App* bench_cmd = hil::rig::add_bench_timing_command(app, bench);
  hil::rig::SuiteOptions suite;
  CLI::App* suite_cmd = hil::rig::add_suite_command(app, suite);
  hil::rig::SelftestOptions selftest;
  CLI::App* selftest_cmd = hil::rig::add_selftest_command(app, selftest);
  // A rig configuration file (the systemd instance's /etc/hil-rig/<instance>.toml): flat TOML whose
  // keys are the long option names above, e.g. dut-cmd = "hil-fw --device {tty}". See
  // config/rig-example.toml.
  app.set_config("--config", "", "read options from this TOML file (keys: the long option names)");
  app.allow_config_extras(CLI::config_extras_mode::error);
  if (const std::string error = config_syntax_error(argc, argv); !error.empty()) {
    std::cerr << "hil-rig: " << error << "\n";
    return hil::rt::kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const CLI::Option* config = app.get_config_ptr();
    if (config != nullptr && config->count() > 0 && e.get_exit_code() != 0) {
      // The file's errors in the wording of every other configuration error (file, key, range).
      std::cerr
          << "hil-rig: "
          << hil::rt::config::config_error_from_cli(config->as<std::string>(), e.what()).what()
          << "\n";
      return hil::rt::kExitUsage;
    }
    // CLI11's own codes (105-114) all mean a bad option: one code for them (exit_codes.hpp).
    return app.exit(e) == 0 ? hil::rt::kExitOk : hil::rt::kExitUsage;
  }
  if (*bench_cmd) return hil::rig::bench_timing_main(bench, opt.plant, opt.plant_config);
  if (*suite_cmd) return hil::rig::suite_main(suite);
  if (*selftest_cmd) return hil::rig::selftest_main(selftest);
  std::optional<hil::rig::Scenario> scenario;
  try {
    if (!opt.scenario.empty()) {
      scenario = hil::rig::load_scenario(opt.scenario);
      hil::rig::apply_scenario_options(*scenario, app, opt);
    }
  } catch (const hil::rt::ConfigError& e) {
    std::cerr << "hil-rig: " << e.what() << "\n";
    return hil::rt::kExitUsage;
  }
  if (const std::string error = hil::rig::check_rig_options(opt); !error.empty()) {
    std::cerr << "hil-rig: " << error << "\n";
    return hil::rt::kExitUsage;
  }
  try {
    return run(opt, std::move(scenario));
  } catch (const hil::rig::InterruptedDuringSetUp& e) {
    spdlog::warn("{}", e.what());
    return hil::rt::kExitInterrupted;
  } catch (const std::exception& e) {
    std::cerr << "hil-rig: " << e.what() << "\n";
    return hil::rt::exit_code_for(e);  // a bad preset or output: nothing was run
  }
}
