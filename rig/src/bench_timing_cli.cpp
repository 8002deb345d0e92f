// `hil-rig bench-timing`: its options and its main; the measurement is in bench_timing.cpp.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <spdlog/spdlog.h>

#include "hil/rig/bench_timing.hpp"
#include "hil/rig/rig_app.hpp"
#include "hil/rig/rig_options.hpp"
#include "hil/rt/cli_parse.hpp"
#include "hil/rt/config_error.hpp"
#include "hil/rt/exit_codes.hpp"
#include "hil/rt/exit_for_exception.hpp"
#include "hil/rt/output_file.hpp"

namespace hil::rig {

CLI::App* add_bench_timing_command(CLI::App& app, BenchTimingOptions& bench) {
  CLI::App* cmd = app.add_subcommand(
      "bench-timing",
      "run the rig's loop and cyclictest alternately with the same settings; print both");
  cmd->option_defaults()->always_capture_default();
  cmd->add_option("--rate-hz", bench.rate_hz, "loop rate, Hz")
      ->check(rt::finite_range(100.0, 100000.0));
  cmd->add_option("--cpu", bench.cpu, "CPU for both (-1 = no pinning)")
      ->check(CLI::Range(-1, 1023));
  cmd->add_option("--seconds", bench.seconds, "total measuring time, s")
      ->check(rt::finite_range(1.0, 86400.0, "seconds"));
  cmd->add_option("--rounds", bench.rounds, "alternations rig/cyclictest")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--priority", bench.priority, "SCHED_FIFO priority for both")
      ->check(CLI::Range(1, 99));
  cmd->add_option("--fw", bench.fw_path, "hil-fw executable (default: next to hil-rig)");
  cmd->add_option("--cyclictest", bench.cyclictest, "cyclictest executable");
  cmd->add_option("--report-json", bench.report_json, "also write the result as JSON");
  cmd->add_option("--dut-cpu", bench.dut_cpu,
                  "CPU for the firmware and the queue drain (-2: another CPU than --cpu, "
                  "-1: not pinned)")
      ->check(CLI::Range(-2, 1023));
  add_overrun_policy_option(*cmd, bench.overrun_policy,
                            "rig loop after an overrun: skip (as cyclictest: one sample per "
                            "stall) or catch-up (the rig's default: every missed cycle recorded "
                            "late)");
  cmd->add_option("--histogram-file", bench.histogram_file,
                  "write both wake-up histograms in cyclictest's format (rig = thread 0, "
                  "cyclictest = thread 1)");
  return cmd;
}

int bench_timing_main(BenchTimingOptions bench, const std::string& plant,
                      const std::string& plant_config) {
  try {
    bench.plant = plant;
    bench.plant_config = plant_config.empty() ? find_plant_config(plant) : plant_config;
    if (bench.fw_path.empty()) {
      bench.fw_path =
          (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "hil-fw").string();
    }
    // Opened before the measurement, so a bad path does not cost the run.
    rt::OutputFile report_out("--report-json", bench.report_json);
    rt::OutputFile histogram("--histogram-file", bench.histogram_file);
    const auto report =
        run_bench_timing(bench, histogram.is_open() ? &histogram.stream() : nullptr);
    histogram.close();
    std::cout << bench_timing_to_text(report);
    if (report_out.is_open()) {
      report_out.stream() << report.dump(2) << "\n";
      report_out.close();
    }
    return rt::kExitOk;
  } catch (const std::exception& e) {
    spdlog::error("bench-timing: {}", e.what());
    return rt::exit_code_for(e);  // a bad preset or output: nothing was measured
  }
}

}  // namespace hil::rig
