#pragma once
// `hil-rig bench-timing`: the rig's own loop (plant, pty link, reference firmware) and cyclictest
// with the same priority, interval and CPU, alternating in one run, so both see the same machine.
// Prints both latency tables and the ratios rig / cyclictest.
#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

#include "hil/rt/periodic_loop.hpp"

namespace hil::rig {

struct BenchTimingOptions {
  double rate_hz = 10000;
  int cpu = -1;         // -1: no pinning (then cyclictest is not pinned either)
  int dut_cpu = -2;     // firmware + drain thread: -2 auto (another CPU than `cpu`), -1 not pinned
  double seconds = 20;  // total measuring time, split evenly between rig and cyclictest
  int rounds = 5;       // alternations
  int priority = 80;
  std::string plant = "rwp";  // any registered plant (hil-rig's --plant)
  std::string plant_config;   // its preset (hil-rig's --plant-config; default: the plant's)
  std::string fw_path;        // hil-fw executable for the DUT side
  std::string cyclictest = "cyclictest";
  std::string report_json;
  std::string histogram_file;  // cyclictest-format histogram: column 0 rig, column 1 cyclictest
  // The rig loop's policy after an overrun. "skip" (default) is what cyclictest does — after a
  // late wake-up it waits for the next release still in the future, one sample per stall — so
  // the two histograms count the same events. "catch-up" (the rig's own default, so that plant
  // time never skips) runs the missed cycles back to back and records each one's lateness: a
  // stall of k periods then adds k late samples where cyclictest adds 1.
  rt::OverrunPolicy overrun_policy = rt::OverrunPolicy::kSkip;
};

// Runs the benchmark and returns the report; throws std::runtime_error (e.g. cyclictest missing).
// Both histograms go to `histogram_out` in cyclictest's format when it is given.
nlohmann::json run_bench_timing(const BenchTimingOptions& options,
                                std::ostream* histogram_out = nullptr);
std::string bench_timing_to_text(const nlohmann::json& report);

}  // namespace hil::rig

namespace CLI {
class App;
}  // namespace CLI

namespace hil::rig {

// Declares `bench-timing` and its options on `app` (defaults shown in --help).
CLI::App* add_bench_timing_command(CLI::App& app, BenchTimingOptions& options);
// Runs it with the plant preset given (or found) for the rig; prints the tables. Returns the exit
// code (hil/rt/exit_codes.hpp).
int bench_timing_main(BenchTimingOptions options, const std::string& plant,
                      const std::string& plant_config);

}  // namespace hil::rig
