// hil-monitor: subscribes to the rig telemetry (DDS topic hil_telemetry), prints one summary line
// per second per rig and a final report (text on stdout, JSON with --report-json).
//
// Exit codes: 0 normal; 1 the report could not be written; 2 DDS setup error (or bad
// --dds-config), or --exit-on-end-of-run given and no sample received; CLI11's codes for bad
// options.

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

// GCC 12 reports a false -Wnull-dereference in std::string code that CLI11 inlines into main
// (CLI::detail::split); the warning is emitted at optimisation time, so a push/pop around the
// include does not reach it.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "hil/monitor/dds_config.hpp"
#include "hil/monitor/telemetry_monitor.hpp"
#include "hil/monitor/telemetry_subscriber.hpp"
#include "hil/monitor/telemetry_topic.hpp"
#include "hil/rt/heap_reserve.hpp"

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
}

int64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

int64_t seconds_to_ns(double s) {
  return static_cast<int64_t>(s * 1e9);
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// "--opt: 2.5e9 s is outside 0..86400 s" instead of CLI11's generic number ranges.
CLI::Validator seconds_in(double lo_s, double hi_s) {
  return CLI::Validator(
      [lo_s, hi_s](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !(v >= lo_s && v <= hi_s)) {
          return fmt::format("'{}' is not a number of seconds in {}..{}", text, lo_s, hi_s);
        }
        return {};
      },
      fmt::format("SECONDS in {}..{}", lo_s, hi_s));
}

struct Options {
  std::string dds_config;
  int domain_id = 0;
  std::string rig;
  double duration_s = 0;
  bool exit_on_end_of_run = false;
  double idle_timeout_s = 5;
  std::string report_json;
  bool quiet = false;
  int heap_reserve_mib = 16;
};

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"hil-monitor: receive HIL rig telemetry over DDS (topic hil_telemetry)"};
  app.add_option("--dds-config", opt.dds_config,
                 "Cyclone DDS XML config; sets CYCLONEDDS_URI (otherwise the caller's "
                 "CYCLONEDDS_URI applies), e.g. config/dds-loopback.xml");
  app.add_option("--domain", opt.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--rig", opt.rig, "only this rig (default: all rigs)")
      ->check([](const std::string& name) {
        return (name.empty() || name.size() > hil::monitor::kMaxRigNameLength)
                   ? fmt::format("'{}' has {} characters; allowed 1..{}", name, name.size(),
                                 hil::monitor::kMaxRigNameLength)
                   : std::string();
      });
  app.add_option("--duration", opt.duration_s, "stop after S seconds; 0: until SIGINT/SIGTERM")
      ->check(seconds_in(0, 1e7));
  app.add_flag("--exit-on-end-of-run", opt.exit_on_end_of_run,
               "exit once every watched rig sent end_of_run, or after --idle-timeout without "
               "samples once some arrived");
  app.add_option("--idle-timeout", opt.idle_timeout_s,
                 "seconds without samples before exiting (with --exit-on-end-of-run)")
      ->check(seconds_in(0.001, 86400));
  app.add_option("--report-json", opt.report_json, "write the final report as JSON to FILE");
  app.add_flag("--quiet", opt.quiet, "no per-second lines (final report only)");
  app.add_option("--heap-reserve-mib", opt.heap_reserve_mib,
                 "pre-touched heap kept for DDS buffers and history caches, so that RSS stays flat "
                 "in a long run (0: none)")
      ->check(CLI::Range(0, 1024));
  CLI11_PARSE(app, argc, argv);
  // Before DDS starts its threads (they keep the malloc arena they start on).
  if (opt.heap_reserve_mib > 0) {
    fmt::print(stderr, "hil-monitor: {}\n",
               hil::rt::reserve_heap(static_cast<std::size_t>(opt.heap_reserve_mib) << 20));
  }

  // Before anything that takes time, so that SIGINT/SIGTERM always end with a report.
  install_stop_handlers();
  if (!opt.dds_config.empty()) {
    try {
      hil::monitor::use_dds_config(opt.dds_config);
    } catch (const std::exception& e) {
      fmt::print(stderr, "hil-monitor: --dds-config: {}\n", e.what());
      return 2;
    }
  }
  // Opened now so that a bad path fails before a long run, not after it.
  std::ofstream report_file;
  if (!opt.report_json.empty()) {
    report_file.open(opt.report_json, std::ios::out | std::ios::trunc);
    if (!report_file) {
      fmt::print(stderr, "hil-monitor: --report-json: cannot open '{}' for writing\n",
                 opt.report_json);
      return 1;
    }
  }

  std::unique_ptr<hil::monitor::TelemetrySubscriber> dds;
  try {
    dds = std::make_unique<hil::monitor::TelemetrySubscriber>(opt.domain_id, opt.rig);
  } catch (const std::exception& e) {
    fmt::print(stderr, "hil-monitor: DDS setup failed: {}\n", e.what());
    return 2;
  }
  hil::monitor::TelemetrySubscriber& subscriber = *dds;
  try {
    hil::monitor::TelemetryMonitor monitor(opt.rig);
    std::vector<hil::monitor::ReceivedTelemetry> batch(
        hil::monitor::TelemetrySubscriber::kTakeBatch);

    // Again after start-up: the reserve must be free on top of what start-up took from it.
    if (opt.heap_reserve_mib > 0) {
      fmt::print(stderr, "hil-monitor: after start-up: {}\n",
                 hil::rt::reserve_heap(static_cast<std::size_t>(opt.heap_reserve_mib) << 20));
    }

    constexpr int64_t kSecondNs = 1'000'000'000;
    const int64_t start_ns = monotonic_now_ns();
    const int64_t duration_ns = seconds_to_ns(opt.duration_s);
    const int64_t idle_timeout_ns = seconds_to_ns(opt.idle_timeout_s);
    int64_t next_tick_ns = start_ns + kSecondNs;
    int64_t last_sample_ns = start_ns;
    const char* ended_by = "signal";

    for (;;) {
      if (g_stop_signal != 0) {
        ended_by = "signal";
        break;
      }
      int64_t now_ns = monotonic_now_ns();
      if (duration_ns > 0 && now_ns - start_ns >= duration_ns) {
        ended_by = "duration";
        break;
      }
      // Short waits keep signals, the second tick and timeouts responsive.
      const int64_t until_tick_ns = std::max<int64_t>(0, next_tick_ns - now_ns);
      subscriber.wait_for_data(
          std::chrono::milliseconds(std::min<int64_t>(100, until_tick_ns / 1'000'000 + 1)));
      bool got_any = false;
      for (;;) {
        const std::size_t n = subscriber.take(batch);
        for (std::size_t i = 0; i < n; ++i) got_any = monitor.accept(batch[i]) || got_any;
        if (n < batch.size()) break;
      }
      now_ns = monotonic_now_ns();
      if (got_any) last_sample_ns = now_ns;
      if (opt.exit_on_end_of_run) {
        if (monitor.all_ended()) {
          ended_by = "end_of_run";
          break;
        }
        if (monitor.any_received() && now_ns - last_sample_ns >= idle_timeout_ns) {
          ended_by = "idle_timeout";
          break;
        }
      }
      if (now_ns >= next_tick_ns) {
        const std::vector<std::string> lines = monitor.close_second(now_ns);
        if (!opt.quiet) {
          for (const std::string& line : lines) fmt::print("{}\n", line);
          std::fflush(stdout);
        }
        while (next_tick_ns <= now_ns) next_tick_ns += kSecondNs;
      }
    }

    const double elapsed_s = static_cast<double>(monotonic_now_ns() - start_ns) / 1e9;
    const uint64_t dds_lost = subscriber.dds_samples_lost();
    fmt::print("{}", monitor.report_text(ended_by, elapsed_s, dds_lost));
    std::fflush(stdout);
    int exit_code = 0;
    if (report_file.is_open()) {
      nlohmann::json report = monitor.report_json(ended_by, elapsed_s, dds_lost);
      const hil::rt::HeapFigures heap = hil::rt::heap_figures();
      report["heap"] = {{"reserve_bytes", static_cast<uint64_t>(opt.heap_reserve_mib) << 20},
                        {"heap_bytes", heap.heap_bytes},
                        {"in_use_bytes", heap.in_use_bytes},
                        {"mmap_bytes", heap.mmap_bytes}};
      report_file << report.dump(2) << '\n';
      report_file.close();
      if (!report_file) {
        fmt::print(stderr, "hil-monitor: --report-json: cannot write '{}'\n", opt.report_json);
        exit_code = 1;
      }
    }
    if (opt.exit_on_end_of_run && !monitor.any_received()) {
      fmt::print(stderr, "hil-monitor: no telemetry received{}\n",
                 opt.rig.empty() ? std::string() : fmt::format(" from rig '{}'", opt.rig));
      exit_code = 2;
    }
    return exit_code;
  } catch (const std::exception& e) {
    fmt::print(stderr, "hil-monitor: DDS error: {}\n", e.what());
    return 2;
  }
}
