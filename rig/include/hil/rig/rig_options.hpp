#pragma once
// hil-rig's options: one struct filled by the command line and by `--config FILE` (TOML whose keys
// are the long option names), so both spell every setting the same way.
#include <cstdint>
#include <optional>
#include <string>

#include "hil/link/make_link.hpp"
#include "hil/monitor/telemetry_topic.hpp"
#include "hil/rt/periodic_loop.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace hil::rig {

// The heap reserve must hold a full telemetry writer history (~41 MiB, see telemetry_topic.hpp)
// on top of what start-up leaves free, or RSS grows whenever the monitor stalls long enough to fill
// it: 32 MiB was too small and failed the CI soak's RSS slope check. 16 MiB on top for the status
// and event writers and DDS's receive side.
inline constexpr int kDefaultHeapReserveMib =
    static_cast<int>(monitor::kTelemetryWriterHistoryBytes >> 20) + 1 + 16;

struct RigOptions {
  std::string rig_name = "rig";
  std::string plant = "rwp";
  std::string plant_config;  // default: config/plants/<plant>.toml found next to the binary
  std::optional<double> plant_rate_hz;  // default: the preset's rate
  std::string scenario;                 // a scenario file (docs/scenarios.md); "" = none
  std::optional<double> initial_angle_deg;
  // The balance threshold in the judged quantity's report unit (deg for the three plants);
  // unset: the plant's own (PlantEntry::judged.default_threshold: 0.5 deg, the robot 1 deg).
  std::optional<double> balance_threshold;
  link::LinkOptions link;
  uint32_t can_bitrate = 500000;   // for the bus-load estimate (the interface is set with ip)
  uint32_t can_data_bitrate = 0;   // CAN FD data phase; 0 = no bit-rate switch
  double can_dut_rate_hz = 200.0;  // expected actuator frame rate of the DUT, for the estimate
  std::string dut_cmd;
  std::string pty_link;  // symlink to the pty slave for a DUT started by someone else
  double duration_s = 10.0;
  double wait_for_dut_s = 2.0;
  double wait_for_monitor_s = 0.0;
  double sensor_rate_hz = 1000.0;
  double telemetry_rate_hz = 1000.0;
  double dut_timeout_ms = 50.0;
  std::string on_dut_silent = "zero";
  std::string dds_config;
  bool no_telemetry = false;
  int priority = 80;
  int publisher_priority = 0;  // SCHED_FIFO of the telemetry publisher thread, 0 = SCHED_OTHER
  std::string policy = "fifo";
  int cpu_dma_latency_us = -1;
  int cpu = -1;
  bool require_rt = false;
  rt::OverrunPolicy overrun_policy = rt::OverrunPolicy::kCatchUp;
  std::string report_json;
  std::string trace_csv;       // the run's trace as CSV (for hil-model identify)
  std::string histogram_file;  // the loop's wake-up latency histogram in cyclictest's format
  bool quiet = false;
  double debug_stall_after_s = -1;  // test hook for the systemd watchdog (hidden option)
  double debug_stall_for_s = -1;    // its length; < 0: until shutdown (hidden option)
  double debug_leak_kib_per_s = 0;  // test hook for the soak's leak check (hidden option)
  int heap_reserve_mib = kDefaultHeapReserveMib;
};

// Declares every option of a rig run on `app` (defaults shown in --help).
void add_rig_options(CLI::App& app, RigOptions& options);
// --overrun-policy NAME: checked against the policies' names, stored as the policy.
void add_overrun_policy_option(CLI::App& app, rt::OverrunPolicy& target,
                               const std::string& description);
// A scenario's settings into `options`, except those given on the command line (`app` after
// parsing): the command line wins, so one suite runs against hil-fw and against a board.
struct Scenario;
void apply_scenario_options(const Scenario& scenario, const CLI::App& app, RigOptions& options);
// Cross-option checks CLI11 cannot express. Returns "" or the error (naming the options and the
// allowed range).
std::string check_rig_options(const RigOptions& options);

}  // namespace hil::rig
