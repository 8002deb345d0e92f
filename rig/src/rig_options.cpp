#include "hil/rig/rig_options.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "hil/link/link_cli.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rig/pty_link.hpp"
#include "hil/rig/scenario.hpp"
#include "hil/rt/cli_parse.hpp"
#include "hil/rt/config_error.hpp"

namespace hil::rig {
namespace {

using rt::finite_range;

void add_link_and_can_options(CLI::App& app, RigOptions& o) {
  link::add_link_options(app, o.link,
                         {link::LinkKind::kPty, link::LinkKind::kSerial, link::LinkKind::kCan});
  app.add_option("--can-bitrate", o.can_bitrate,
                 "--link can: the bus's bitrate, bit/s, for the bus-load estimate")
      ->check(CLI::Range(10000u, 1000000u));
  app.add_option("--can-data-bitrate", o.can_data_bitrate,
                 "--link can --can-fd: data-phase bitrate, bit/s (0 = no bit-rate switch)")
      ->check(CLI::Range(0u, 12000000u));
  app.add_option("--can-dut-rate-hz", o.can_dut_rate_hz,
                 "--link can: the DUT's actuator frame rate, Hz, for the bus-load estimate")
      ->check(finite_range(0.0, 100000.0));
  app.add_option("--dut-cmd", o.dut_cmd,
                 "command that starts the DUT; {tty} becomes the link path (--link can: the "
                 "interface name), {preset} the plant preset; hil-rig's folder is first on its "
                 "PATH");
  app.add_option("--pty-link", o.pty_link,
                 "create this symlink to the pty slave (for a DUT started elsewhere)");
}

void add_run_options(CLI::App& app, RigOptions& o) {
  app.add_option("--duration", o.duration_s, "plant time to run, s (0 = until SIGINT/SIGTERM)")
      ->check(finite_range(0.0, 1e7));
  app.add_option("--wait-for-dut", o.wait_for_dut_s,
                 "hold the plant until the DUT answers, at most this long, s (0 = start at once)")
      ->check(finite_range(0.0, 3600.0));
  app.add_option("--wait-for-monitor", o.wait_for_monitor_s,
                 "wait up to this long for a telemetry reader before starting, s")
      ->check(finite_range(0.0, 3600.0));
  app.add_option("--sensor-rate-hz", o.sensor_rate_hz,
                 "sensor frame rate, Hz (divides the plant rate)")
      ->check(finite_range(1e-3, 1e6));
  app.add_option("--telemetry-rate-hz", o.telemetry_rate_hz,
                 "telemetry rate, Hz (divides the plant rate)")
      ->check(finite_range(1e-3, 1e6));
  app.add_option("--dut-timeout-ms", o.dut_timeout_ms,
                 "no actuator frame for this long = DUT silent, ms")
      ->check(finite_range(1.0, 60000.0));
  app.add_option("--on-dut-silent", o.on_dut_silent, "PWM when the DUT is silent: zero or hold")
      ->check(CLI::IsMember({"zero", "hold"}));
}

void add_rt_options(CLI::App& app, RigOptions& o) {
  app.add_option("--priority", o.priority, "SCHED_FIFO priority of the loop thread")
      ->check(CLI::Range(1, 99));
  app.add_option("--publisher-priority", o.publisher_priority,
                 "SCHED_FIFO priority of the telemetry publisher thread, below --priority "
                 "(0 = SCHED_OTHER; for 10 kHz telemetry on a loaded host, docs/monitor.md)")
      ->check(CLI::Range(0, 98));
  app.add_option("--policy", o.policy,
                 "loop thread policy: fifo, rr, deadline (runtime = period/2) or other")
      ->check(CLI::IsMember({"fifo", "rr", "deadline", "other"}));
  app.add_option("--cpu-dma-latency-us", o.cpu_dma_latency_us,
                 "hold /dev/cpu_dma_latency at this value during the run (-1 = don't)")
      ->check(CLI::Range(-1, 100000));
  app.add_option("--cpu", o.cpu, "pin the loop thread to this CPU (-1 = no pinning)")
      ->check(CLI::Range(-1, 1023));
  app.add_flag("--require-rt", o.require_rt,
               "refuse to run unless SCHED_FIFO, affinity and mlockall are granted");
  add_overrun_policy_option(
      app, o.overrun_policy,
      "after an overrun: catch-up (run the missed periods late) or skip (drop them)");
  app.add_option("--heap-reserve-mib", o.heap_reserve_mib,
                 "pre-touched heap kept for DDS buffers and history caches, so that RSS stays flat "
                 "in a long run; the default holds a full telemetry writer history (0: none)")
      ->check(CLI::Range(0, 1024));
}

void add_output_options(CLI::App& app, RigOptions& o) {
  app.add_option("--dds-config", o.dds_config,
                 "Cyclone DDS XML configuration (sets CYCLONEDDS_URI)")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-telemetry", o.no_telemetry, "do not publish telemetry over DDS");
  app.add_option("--report-json", o.report_json, "also write the report as JSON to this file");
  app.add_option("--trace-csv", o.trace_csv,
                 "write the run's trace (time, judged quantity, applied duties, state) as CSV; "
                 "its period is the scenario's trace_period_s");
  app.add_option("--histogram-file", o.histogram_file,
                 "write the loop's wake-up latency histogram (1 us bins) in cyclictest's format");
  app.add_flag("--quiet", o.quiet, "no text report");
  // Test hooks (hidden): the loop thread stalls S seconds after its first cycle, for
  // --debug-stall-for seconds or until shutdown, so that tests can check the systemd watchdog;
  // and a leak at a steady rate, so that tests can check that a soak fails on it. Never set
  // these in a service.
  app.add_option("--debug-stall-after", o.debug_stall_after_s)
      ->group("")
      ->check(finite_range(0.0, 1e7));
  app.add_option("--debug-stall-for", o.debug_stall_for_s)
      ->group("")
      ->check(finite_range(0.0, 1e7));
  app.add_option("--debug-leak-kib-per-s", o.debug_leak_kib_per_s)
      ->group("")
      ->check(finite_range(0.0, 1e5));
}

}  // namespace

void add_overrun_policy_option(CLI::App& app, rt::OverrunPolicy& target,
                               const std::string& description) {
  const auto& names = rt::overrun_policy_names();
  app.add_option_function<std::string>(
         "--overrun-policy",
         [&target, &names](const std::string& name) { target = names.at(name); },
         description + " [default: " + rt::to_string(target) + "]")
      ->check(CLI::IsMember(names));
}

void add_rig_options(CLI::App& app, RigOptions& o) {
  app.option_defaults()->always_capture_default();
  app.add_option("--rig-name", o.rig_name, "name of this rig on the DDS domain");
  app.add_option("--plant", o.plant, "plant model")->check(CLI::IsMember(plant::plant_choices()));
  app.add_option("--plant-config", o.plant_config,
                 "plant TOML (default config/plants/<plant>.toml)")
      ->check(CLI::ExistingFile);
  app.add_option("--scenario", o.scenario,
                 "run this scenario file (docs/scenarios.md): plant, DUT, faults, criteria")
      ->check(CLI::ExistingFile);
  app.add_option("--plant-rate-hz", o.plant_rate_hz,
                 "plant integration and loop rate, Hz (default: the preset's)")
      ->check(finite_range(10.0, 100000.0));
  app.add_option("--initial-angle-deg", o.initial_angle_deg,
                 "override the initial angle from upright, deg")
      ->check(finite_range(-180.0, 180.0));
  app.add_option("--balance-threshold", o.balance_threshold,
                 "balanced = |judged quantity| below this, in its report unit (deg for every "
                 "plant today); default: the plant's (0.5; the robot 1, its encoders' quantum)")
      ->check(rt::finite_positive(180.0));
  add_link_and_can_options(app, o);
  add_run_options(app, o);
  add_rt_options(app, o);
  add_output_options(app, o);
}

void apply_scenario_options(const Scenario& s, const CLI::App& app, RigOptions& o) {
  const auto unset = [&](const char* option) { return app.count(option) == 0; };
  if (unset("--plant")) o.plant = s.plant;
  if (unset("--plant-config") && !s.preset.empty()) o.plant_config = s.preset;
  if (unset("--plant-rate-hz") && s.plant_rate_hz) o.plant_rate_hz = s.plant_rate_hz;
  if (unset("--initial-angle-deg") && s.initial_angle_deg)
    o.initial_angle_deg = s.initial_angle_deg;
  if (unset("--duration") && s.duration_s) o.duration_s = *s.duration_s;
  // The DUT: any DUT option on the command line replaces the scenario's DUT as a whole.
  const bool cli_dut = !unset("--dut-cmd") || !unset("--link") || !unset("--device") ||
                       !unset("--can-iface") || !unset("--pty-link");
  if (cli_dut) return;
  if (s.dut_cmd) o.dut_cmd = *s.dut_cmd;
  if (s.link) {
    const auto names = link::link_kind_names();
    const auto it = std::find(names.begin(), names.end(), *s.link);
    if (it == names.end()) {
      throw rt::ConfigError(s.file, "dut.link",
                            s.file + ": dut.link = \"" + *s.link +
                                "\": unknown link; allowed \"pty\" | \"serial\" | \"can\"");
    }
    o.link.kind = static_cast<link::LinkKind>(it - names.begin());
  }
  if (s.device) o.link.device = *s.device;
  if (s.can_iface) o.link.can_iface = *s.can_iface;
}

std::string check_rig_options(const RigOptions& o) {
  if (o.link.kind == link::LinkKind::kSerial && o.link.device.empty()) {
    return "--link serial needs --device PATH";
  }
  // Before any work: the path belongs to the user (issue 15: a plant TOML there vanished).
  if (!o.pty_link.empty()) {
    if (std::string problem = pty_link_problem(o.pty_link); !problem.empty()) return problem;
  }
  // A run shorter than one sensor period exchanges nothing; --duration 1e-9 used to end in "run
  // did not finish in time".
  if (o.duration_s > 0 && o.duration_s * o.sensor_rate_hz < 1.0) {
    return fmt::format(
        "--duration {} is shorter than one sensor period (1 / --sensor-rate-hz = {} s); allowed 0 "
        "(until SIGINT/SIGTERM) or [{}, 1e7]",
        o.duration_s, 1.0 / o.sensor_rate_hz, 1.0 / o.sensor_rate_hz);
  }
  // Under SCHED_DEADLINE the loop outranks every FIFO thread; with OTHER there is no order.
  if (o.publisher_priority > 0 && (o.policy == "fifo" || o.policy == "rr") &&
      o.publisher_priority >= o.priority) {
    return fmt::format(
        "--publisher-priority {} must be below the loop's --priority {} (allowed 0..{})",
        o.publisher_priority, o.priority, o.priority - 1);
  }
  return "";
}

}  // namespace hil::rig
