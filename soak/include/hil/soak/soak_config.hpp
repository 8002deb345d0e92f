#pragma once
// The soak configuration (TOML): how long to run, what to pass to the rig and monitor, how to
// analyse the record, and the pass/fail thresholds. See config/soak-ci.toml for every key.
#include <optional>
#include <string>
#include <vector>

#include "hil/rt/config_error.hpp"

namespace hil::soak {

// Bad configuration: the message names the file, the key and the allowed range.
using SoakConfigError = hil::rt::ConfigError;

// Paths: a relative run.dds_config is relative to the directory of the configuration file (not
// to hil-soak's working directory), and "{configdir}" in rig_args, monitor_args and dut_cmd
// expands to that directory; load_soak_config() returns them resolved. "{bindir}" in dut_cmd is
// the directory of the binaries (expanded by the runner).
struct SoakRunConfig {
  double duration_s = 300;       // plant time the rig runs
  double sample_interval_s = 5;  // RSS / fd sampling period
  std::string dds_config;        // default: the shipped dds-loopback.xml
  // The DUT link, as hil-rig's --link/--device/--baud/--can-iface: "pty" (the rig creates one and
  // starts dut_cmd on it), "serial" (a board on a tty) or "can" (a board on a SocketCAN interface).
  std::string link = "pty";
  std::string device;              // serial: the tty
  int baud = 921600;               // serial
  std::string can_iface = "can0";  // can
  // default with link = "pty": "<bindir>/hil-fw --device {tty} --rig-timeout 3600"; with serial or
  // can none (the board is already running) unless given.
  std::string dut_cmd;
  std::vector<std::string> rig_args;  // appended to hil-rig's command line
  std::vector<std::string> monitor_args;
};

struct SoakAnalysisConfig {
  double warmup_s = 60;    // samples before this are left out of the trend fits
  double interval_s = 60;  // length of one row of the per-interval timing table
  // Estimated journal storage per log line beyond its text (entry object, per-entry field
  // references, indexes); see docs/deployment.md for where the figure comes from.
  double journal_overhead_bytes_per_line = 800;
  std::string title = "HIL soak run";
  std::string note;  // free text copied into the report (e.g. machine load during the run)
};

// Every limit is optional: an absent key is not checked (and the report says so).
struct SoakThresholds {
  std::optional<double> rss_slope_kib_per_h_max;  // per process, least squares after warm-up
  std::optional<double> rss_growth_kib_max;       // per process, last - first after warm-up
  std::optional<double> fd_growth_max;            // per process, max - first after warm-up
  std::optional<double> overrun_fraction_max;     // overruns / cycles
  std::optional<double> wakeup_max_us_max;        // worst wake-up latency of the whole run
  std::optional<double> telemetry_missing_max;    // samples the monitor never received
  std::optional<double> telemetry_queue_drops_max;
  std::optional<double> link_bad_frames_max;
  std::optional<double> dut_alive_fraction_min;  // seconds the DUT was alive / seconds
  std::optional<double> dut_latency_p99_us_max;
  std::optional<double> log_bytes_per_h_max;
  bool require_clean_exit = true;  // rig and monitor exit 0, monitor saw end_of_run
};

struct SoakConfig {
  std::string path;  // file it came from ("" for defaults)
  SoakRunConfig run;
  SoakAnalysisConfig analysis;
  SoakThresholds thresholds;
};

SoakConfig load_soak_config(const std::string& path);

}  // namespace hil::soak
