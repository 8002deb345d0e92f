// hil-monitor: subscribes to the rigs' telemetry (DDS topic hil_telemetry) and their statistics,
// events and status (rig_topics.idl); prints one summary line per second per rig (or a live
// table, --live), evaluates the deadline checks of --checks FILE, records telemetry as CSV
// (--record) and writes a final report (text on stdout, JSON with --report-json). docs/monitor.md.
//
// Exit codes (hil/rt/exit_codes.hpp): 0 normal; 1 --check and a check failed (a deadline check,
// or rig_alive / end_of_run / unique_rig_name: docs/monitor.md "Rig checks"); 2 bad option,
// --dds-config or --checks file, or DDS setup error; 3 --check and nothing was checked (no
// statistics received); 5 --exit-on-end-of-run given and no sample received; 6 the report or the
// recording could not be written, or a DDS error during the run.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

// GCC 12 reports a false -Wnull-dereference in std::string code that CLI11 inlines into main
// (CLI::detail::split); the warning is emitted at optimisation time, so a push/pop around the
// include does not reach it.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "hil/monitor/csv_recorder.hpp"
#include "hil/monitor/dds_config.hpp"
#include "hil/monitor/deadline_checks.hpp"
#include "hil/monitor/live_view.hpp"
#include "hil/monitor/rig_directory.hpp"
#include "hil/monitor/rig_topics_reader.hpp"
#include "hil/monitor/rig_topics_writer.hpp"
#include "hil/monitor/telemetry_monitor.hpp"
#include "hil/monitor/telemetry_subscriber.hpp"
#include "hil/monitor/telemetry_topic.hpp"
#include "hil/rt/cli_parse.hpp"
#include "hil/rt/clock.hpp"
#include "hil/rt/exit_codes.hpp"
#include "hil/rt/heap_reserve.hpp"
#include "hil/rt/output_file.hpp"
#include "hil/rt/stop_signals.hpp"

namespace {

int64_t seconds_to_ns(double s) {
  return static_cast<int64_t>(s * 1e9);
}

// "--opt: 2.5e9 s is outside 0..86400 s" instead of CLI11's generic number ranges.
CLI::Validator seconds_in(double lo_s, double hi_s) {
  return hil::rt::finite_range(lo_s, hi_s, "seconds");
}

struct Options {
  std::string dds_config;
  int domain_id = 0;
  std::string rig;
  double duration_s = 0;
  bool exit_on_end_of_run = false;
  double idle_timeout_s = 5;
  double start_timeout_s = 60;
  std::string report_json;
  bool quiet = false;
  int heap_reserve_mib = 16;
  bool live = false;
  std::string checks_file;
  bool check = false;
  std::string record;
  uint64_t record_max_bytes = 100ull << 20;
};

double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
}

std::string event_source() {
  std::array<char, 64> host{};
  gethostname(host.data(), host.size() - 1);
  return fmt::format("monitor:{}:{}", std::string(host.data()).substr(0, 12), ::getpid());
}

void add_options(CLI::App& app, Options& opt) {
  app.footer(hil::rt::exit_code_table());
  app.option_defaults()->always_capture_default();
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
  app.add_flag(
      "--exit-on-end-of-run", opt.exit_on_end_of_run,
      "exit once every watched rig sent end_of_run or was lost, after --idle-timeout without "
      "samples once some arrived, or after --start-timeout if none ever did");
  app.add_option("--idle-timeout", opt.idle_timeout_s,
                 "seconds without samples before exiting (with --exit-on-end-of-run)")
      ->check(seconds_in(0.001, 86400));
  app.add_option("--start-timeout", opt.start_timeout_s,
                 "with --exit-on-end-of-run: seconds to wait for the first sample before exiting "
                 "5 (peer missing); 0: forever")
      ->check(seconds_in(0, 86400));
  app.add_option("--report-json", opt.report_json, "write the final report as JSON to FILE");
  app.add_flag("--quiet", opt.quiet, "no per-second lines (final report only)");
  app.add_option("--heap-reserve-mib", opt.heap_reserve_mib,
                 "pre-touched heap kept for DDS buffers and history caches, so that RSS stays flat "
                 "in a long run (0: none)")
      ->check(CLI::Range(0, 1024));
  app.add_flag("--live", opt.live,
               "a table of every rig, redrawn each second, instead of the per-second lines");
  app.add_option("--checks", opt.checks_file,
                 "deadline checks (TOML, e.g. config/monitor-checks.toml): violations are printed "
                 "and published as events");
  app.add_flag("--check", opt.check,
               "exit 1 if any check of --checks failed, or a rig was lost, never ended its run or "
               "shared its name with another (rig_alive, end_of_run, unique_rig_name); 3 if "
               "nothing could be checked");
  app.add_option("--record", opt.record,
                 "write every telemetry sample to this CSV file (rotated: FILE, FILE.1, ...)");
  app.add_option("--record-max-bytes", opt.record_max_bytes,
                 "start a new --record file when one would exceed this size")
      ->check(CLI::Range(uint64_t{4096}, uint64_t{1} << 50));
}

// The heap reserve (--heap-reserve-mib), touched now; `when` prefixes the printed figures.
void reserve_heap(const Options& opt, const char* when) {
  if (opt.heap_reserve_mib > 0) {
    fmt::print(stderr, "hil-monitor: {}{}\n", when,
               hil::rt::reserve_heap(static_cast<std::size_t>(opt.heap_reserve_mib) << 20));
  }
}

// -1 to go on, or the exit code (the error is printed).
int apply_dds_config(const Options& opt) {
  if (!opt.dds_config.empty()) {
    try {
      hil::monitor::use_dds_config(opt.dds_config);
    } catch (const std::exception& e) {
      fmt::print(stderr, "hil-monitor: --dds-config: {}\n", e.what());
      return hil::rt::kExitUsage;
    }
  }
  return -1;
}

// The report file, the deadline checks and the recording: each only when asked for.
struct Outputs {
  hil::rt::OutputFile report_file;
  std::unique_ptr<hil::monitor::DeadlineChecker> checker;
  std::unique_ptr<hil::monitor::CsvRecorder> recorder;
};

// -1 to go on, or the exit code (the error is printed).
int open_outputs(const Options& opt, Outputs& out) {
  // Opened now so that a bad path fails before a long run, not after it.
  try {
    out.report_file = hil::rt::OutputFile("--report-json", opt.report_json);
  } catch (const hil::rt::OutputOpenError& e) {
    fmt::print(stderr, "hil-monitor: {}\n", e.what());
    return hil::rt::kExitUsage;
  }
  if (!opt.checks_file.empty()) {
    try {
      out.checker = std::make_unique<hil::monitor::DeadlineChecker>(
          hil::monitor::load_checks_config(opt.checks_file));
    } catch (const std::exception& e) {
      fmt::print(stderr, "hil-monitor: --checks: {}\n", e.what());
      return hil::rt::kExitUsage;
    }
  }
  if (!opt.record.empty()) {
    try {
      out.recorder =
          std::make_unique<hil::monitor::CsvRecorder>(opt.record, opt.record_max_bytes, opt.rig);
    } catch (const std::exception& e) {
      fmt::print(stderr, "hil-monitor: {}\n", e.what());
      return hil::rt::kExitRuntimeError;
    }
  }
  return -1;
}

struct DdsEndpoints {
  std::unique_ptr<hil::monitor::TelemetrySubscriber> subscriber;
  std::unique_ptr<hil::monitor::RigTopicsReader> topics;
  std::unique_ptr<hil::monitor::RigTopicsWriter> event_writer;  // with --checks: violations
};

// -1 to go on, or the exit code (the error is printed).
int open_dds(const Options& opt, bool with_event_writer, DdsEndpoints& dds) {
  try {
    dds.subscriber = std::make_unique<hil::monitor::TelemetrySubscriber>(opt.domain_id, opt.rig);
    dds.topics = std::make_unique<hil::monitor::RigTopicsReader>(dds.subscriber->participant());
    if (with_event_writer) {
      dds.event_writer = std::make_unique<hil::monitor::RigTopicsWriter>(
          dds.subscriber->participant(), "", event_source());
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "hil-monitor: DDS setup failed: {}\n", e.what());
    return hil::rt::kExitUsage;
  }
  return -1;
}

// What the final report states about the run as a whole.
// One verdict on a rig itself (MonitorRun::rig_checks).
struct RigCheck {
  std::string rig, check, text;
  bool passed = true;
};

struct RunFigures {
  const char* ended_by = "signal";
  double elapsed_s = 0;
  double cpu_s = 0;
  uint64_t dds_lost = 0;
  std::vector<RigCheck> rig_checks;
};

// One monitoring run: the receive loop (telemetry, the 1 Hz rig topics, checks, recording,
// per-second output) and the final report and exit code.
struct MonitorRun {
  static constexpr int64_t kSecondNs = 1'000'000'000;

  MonitorRun(const Options& options, Outputs& outs, DdsEndpoints& endpoints)
      : opt(options), outputs(outs), dds(endpoints) {}

  const Options& opt;
  Outputs& outputs;
  DdsEndpoints& dds;
  hil::monitor::TelemetryMonitor monitor{opt.rig};
  hil::monitor::RigDirectory directory{opt.rig};
  std::vector<hil::monitor::TimingStatisticsSample> timing;
  std::vector<hil::monitor::LinkStatisticsSample> links;
  std::vector<hil::monitor::EventSample> events;
  std::vector<hil::monitor::RigStatusSample> statuses;
  std::vector<hil::monitor::PortTableSample> port_tables;
  std::vector<hil::monitor::ReceivedTelemetry> batch =
      std::vector<hil::monitor::ReceivedTelemetry>(hil::monitor::TelemetrySubscriber::kTakeBatch);
  int64_t next_topics_ns = 0;
  int64_t start_ns = 0;
  const bool lines = !opt.quiet && !opt.live;

  void report_violations(const std::vector<hil::monitor::Violation>& vs) {
    for (const auto& v : vs) {
      fmt::print("hil-monitor: CHECK FAILED {}\n", v.text);
      hil::monitor::RigInfo& info = directory.rig(v.rig);
      ++info.check_violations;
      info.last_violation = v.check;
      if (dds.event_writer) {
        hil::monitor::EventSample e;
        hil::monitor::set_fixed(e.rig_name, v.rig);
        e.time_ns = hil::rt::monotonic_ns();
        hil::monitor::set_fixed(e.kind, v.event_kind);
        hil::monitor::set_fixed(e.check, v.check);
        e.value = v.value;
        e.limit = v.limit;
        hil::monitor::set_fixed(e.text, v.text);
        dds.event_writer->publish(e);
      }
    }
    if (!vs.empty()) std::fflush(stdout);
  }

  // hil_ports: validated by the directory, then the recording's named columns.
  void poll_ports() {
    port_tables.clear();
    dds.topics->take(port_tables);
    for (const auto& t : port_tables) {
      const uint64_t rejected = directory.rejected_port_tables();
      if (directory.accept(t)) {
        if (outputs.recorder) outputs.recorder->set_ports(t);
        monitor.set_judged_state(hil::monitor::view(t.rig_name), t.judged_state);
      }
      if (directory.rejected_port_tables() != rejected)
        fmt::print(stderr, "hil-monitor: rejected {}\n", directory.last_rejection());
    }
  }

  // The 1 Hz topics: taken at most every 50 ms (the telemetry wait wakes far more often).
  void poll_topics() {
    hil::monitor::RigTopicsReader& topics = *dds.topics;
    const auto& checker = outputs.checker;
    poll_ports();
    // The gone writers before the statuses, applied after them: a rig that wrote "stopped" and
    // then exited is not lost (its "stopped" arrived before its writer went, so it is taken here).
    const std::vector<uint64_t> gone = topics.take_gone_status_writers();
    statuses.clear();
    topics.take(statuses);
    for (const auto& st : statuses) directory.accept(st);
    directory.writers_gone(gone);
    for (const auto& a : directory.take_alerts()) {
      fmt::print("hil-monitor: {} [{}] {}\n",
                 hil::monitor::view(a.kind) == std::string_view("rig_lost") ? "RIG LOST"
                                                                            : "DUPLICATE RIG NAME",
                 hil::monitor::view(a.rig_name), hil::monitor::view(a.text));
      std::fflush(stdout);
    }
    timing.clear();
    topics.take(timing);
    for (const auto& t : timing) {
      if (directory.accept(t) && checker) report_violations(checker->on_timing(t));
    }
    links.clear();
    topics.take(links);
    for (const auto& l : links) {
      if (directory.accept(l) && checker) report_violations(checker->on_link(l));
    }
    events.clear();
    topics.take(events);
    for (const auto& e : events) {
      if (directory.accept(e) && lines && hil::monitor::view(e.source) == "rig") {
        fmt::print("hil-monitor: event [{}] {}: {}\n", hil::monitor::view(e.rig_name),
                   hil::monitor::view(e.kind), hil::monitor::view(e.text));
      }
    }
  }

  // Every waiting telemetry sample into the statistics (and the recording); true if any was
  // from a watched rig.
  bool take_telemetry() {
    bool got_any = false;
    for (;;) {
      const std::size_t n = dds.subscriber->take(batch);
      // Columns: named if the port table is known by the first row.
      if (n > 0 && outputs.recorder && outputs.recorder->rows() == 0) poll_ports();
      for (std::size_t i = 0; i < n; ++i) {
        const bool watched = monitor.accept(batch[i]);
        if (watched && outputs.recorder) outputs.recorder->record(batch[i]);
        got_any = watched || got_any;
      }
      if (n < batch.size()) return got_any;
    }
  }

  // The rig writes its stop event and "stopped" status right after its end_of_run sample: wait
  // (up to 3 s) for them, so the report has the rig's complete story.
  void wait_for_rigs_stopped() {
    const int64_t give_up_ns = hil::rt::monotonic_ns() + 3'000'000'000;
    for (;;) {
      poll_topics();
      bool all_stopped = true;
      for (const auto& [name, stats] : monitor.rigs()) {
        const auto it = directory.rigs().find(name);
        all_stopped = all_stopped && it != directory.rigs().end() && it->second.status &&
                      hil::monitor::view(it->second.status->state) == "stopped";
      }
      if (all_stopped || hil::rt::monotonic_ns() > give_up_ns) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  // True when some watched rig was lost and every other one has ended its run.
  bool all_ended_or_lost() const {
    bool any_lost = false;
    for (const auto& [name, stats] : monitor.rigs()) {
      const auto it = directory.rigs().find(name);
      const bool lost = it != directory.rigs().end() && it->second.lost_now();
      if (!lost && !stats.end_of_run_seen()) return false;
      any_lost = any_lost || lost;
    }
    return any_lost;
  }

  // The second's summary lines (or the live table).
  void print_second(int64_t now_ns) {
    const auto windows = monitor.close_windows(now_ns);
    if (opt.live && !opt.quiet) {
      fmt::print("{}", hil::monitor::render_live_view(windows, directory,
                                                      static_cast<double>(now_ns - start_ns) / 1e9,
                                                      isatty(STDOUT_FILENO) != 0));
      std::fflush(stdout);
    } else if (lines) {
      for (const auto& [name, w] : windows) {
        fmt::print("{}\n", hil::monitor::format_summary_line(name, w));
      }
      std::fflush(stdout);
    }
  }

  // Until a signal, --duration, or (--exit-on-end-of-run) end_of_run or the idle timeout;
  // returns which of them ended the run.
  const char* receive_until_end(hil::rt::StopSignals& stop_signals) {
    start_ns = hil::rt::monotonic_ns();
    const int64_t duration_ns = seconds_to_ns(opt.duration_s);
    const int64_t idle_timeout_ns = seconds_to_ns(opt.idle_timeout_s);
    const int64_t start_timeout_ns = seconds_to_ns(opt.start_timeout_s);
    int64_t next_tick_ns = start_ns + kSecondNs;
    int64_t last_sample_ns = start_ns;
    for (;;) {
      if (stop_signals.requested()) return "signal";
      int64_t now_ns = hil::rt::monotonic_ns();
      if (duration_ns > 0 && now_ns - start_ns >= duration_ns) return "duration";
      // Short waits keep signals, the second tick and timeouts responsive.
      const int64_t until_tick_ns = std::max<int64_t>(0, next_tick_ns - now_ns);
      dds.subscriber->wait_for_data(
          std::chrono::milliseconds(std::min<int64_t>(100, until_tick_ns / 1'000'000 + 1)));
      const bool got_any = take_telemetry();
      now_ns = hil::rt::monotonic_ns();
      if (now_ns >= next_topics_ns) {
        poll_topics();
        next_topics_ns = now_ns + 50'000'000;
      }
      if (got_any) last_sample_ns = now_ns;
      if (opt.exit_on_end_of_run) {
        if (monitor.all_ended()) {
          wait_for_rigs_stopped();
          return "end_of_run";
        }
        // Every rig either ended or vanished (its liveliness lease ran out): nothing more comes.
        if (all_ended_or_lost()) return "rig_lost";
        if (monitor.any_received() && now_ns - last_sample_ns >= idle_timeout_ns) {
          return "idle_timeout";
        }
        // A rig that failed at start-up never sends: without this the monitor (and a script
        // waiting for it) would wait forever (issue 15).
        if (!monitor.any_received() && start_timeout_ns > 0 &&
            now_ns - start_ns >= start_timeout_ns) {
          return "start_timeout";
        }
      }
      if (now_ns >= next_tick_ns) {
        print_second(now_ns);
        // Whole rows reach the file once a second: a SIGKILL loses at most the last second.
        if (outputs.recorder) outputs.recorder->flush();
        while (next_tick_ns <= now_ns) next_tick_ns += kSecondNs;
      }
    }
  }

  // Closes the recording; false (printed) if it could not be completed.
  bool close_recording() {
    try {
      outputs.recorder->close();
    } catch (const std::exception& e) {
      fmt::print(stderr, "hil-monitor: {}\n", e.what());
      return false;
    }
    return true;
  }

  nlohmann::json recording_json() const {
    if (!outputs.recorder) return nullptr;
    const hil::monitor::CsvRecorder& recorder = *outputs.recorder;
    return {{"rows", recorder.rows()},
            {"files", recorder.files()},
            {"gap_events", recorder.gap_events()},
            {"missing", recorder.missing()},
            {"out_of_order", recorder.out_of_order()}};
  }

  std::string report_text(const RunFigures& f) const {
    std::string text = monitor.report_text(f.ended_by, f.elapsed_s, f.dds_lost);
    for (const auto& [name, r] : directory.rigs()) {
      text += fmt::format(
          "  rig '{}': status {}, {} timing / {} link statistics ({} missing), {} "
          "events\n",
          name, r.status ? hil::monitor::view(r.status->state) : "unknown", r.timing_seq.received(),
          r.link_seq.received(), r.timing_seq.missing() + r.link_seq.missing(), r.events_total);
      if (r.lost) text += fmt::format("    LOST: {}\n", r.lost_text);
      if (r.duplicate_name) text += fmt::format("    DUPLICATE NAME: {}\n", r.duplicate_text);
    }
    for (const auto& c : f.rig_checks) {
      if (!c.passed) text += fmt::format("  check {} [{}] FAILED: {}\n", c.check, c.rig, c.text);
    }
    if (outputs.checker) text += outputs.checker->report_text();
    if (const auto& recorder = outputs.recorder) {
      text += fmt::format("  recording: {} rows in {} file(s), sequence gaps {} ({} missing)\n",
                          recorder->rows(), recorder->files().size(), recorder->gap_events(),
                          recorder->missing());
    }
    text += fmt::format("  cpu: {:.2f} s over {:.1f} s ({:.1f} % of one CPU)\n", f.cpu_s,
                        f.elapsed_s, f.elapsed_s > 0 ? 100.0 * f.cpu_s / f.elapsed_s : 0.0);
    return text;
  }

  nlohmann::json report_json(const RunFigures& f) const {
    nlohmann::json j = monitor.report_json(f.ended_by, f.elapsed_s, f.dds_lost);
    j["rig_topics"] = directory.report_json();
    j["checks"] = outputs.checker ? outputs.checker->report_json() : nlohmann::json(nullptr);
    j["rig_checks"] = rig_checks_json(f.rig_checks);
    j["recording"] = recording_json();
    j["cpu"] = {{"seconds", f.cpu_s},
                {"percent_of_one_cpu", f.elapsed_s > 0 ? 100.0 * f.cpu_s / f.elapsed_s : 0.0}};
    const hil::rt::HeapFigures heap = hil::rt::heap_figures();
    j["heap"] = {{"reserve_bytes", static_cast<uint64_t>(opt.heap_reserve_mib) << 20},
                 {"heap_bytes", heap.heap_bytes},
                 {"in_use_bytes", heap.in_use_bytes},
                 {"mmap_bytes", heap.mmap_bytes}};
    return j;
  }

  // --report-json; false (printed) if the file could not be written.
  bool write_report_json(const RunFigures& f) {
    try {
      // Names in it come over DDS (any bytes): invalid UTF-8 is replaced, never a lost report.
      outputs.report_file.stream()
          << report_json(f).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
      outputs.report_file.close();
    } catch (const std::exception& e) {
      fmt::print(stderr, "hil-monitor: {}\n", e.what());
      return false;
    }
    return true;
  }

  // The checks on the rigs themselves, judged whether or not --check is given: rig_alive (the
  // rig was not lost), end_of_run (the monitor ran until the rig's end and saw it: judged when it
  // stopped for --exit-on-end-of-run, not on --duration or a signal), unique_rig_name.
  std::vector<RigCheck> rig_checks(const char* ended_by) const {
    std::vector<RigCheck> out;
    const bool run_over = opt.exit_on_end_of_run && std::string_view(ended_by) != "duration" &&
                          std::string_view(ended_by) != "signal";
    for (const auto& [name, r] : directory.rigs()) {
      out.push_back({name, "rig_alive", r.lost ? r.lost_text : "", !r.lost});
      out.push_back({name, "unique_rig_name", r.duplicate_text, !r.duplicate_name});
    }
    for (const auto& [name, stats] : monitor.rigs()) {
      if (!run_over) break;
      const bool ended = stats.end_of_run_seen();
      out.push_back({name, "end_of_run",
                     ended ? ""
                           : fmt::format("rig '{}' never ended its run (monitor ended by {})", name,
                                         ended_by),
                     ended});
    }
    return out;
  }

  static nlohmann::json rig_checks_json(const std::vector<RigCheck>& checks) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& c : checks) {
      a.push_back({{"rig", c.rig}, {"check", c.check}, {"passed", c.passed}, {"text", c.text}});
    }
    return a;
  }

  // --exit-on-end-of-run without telemetry, then --check's verdict, over exit_code so far.
  int verdict(int exit_code, const std::vector<RigCheck>& checks) const {
    if (opt.exit_on_end_of_run && !monitor.any_received()) {
      fmt::print(stderr, "hil-monitor: no telemetry received{}\n",
                 opt.rig.empty() ? std::string() : fmt::format(" from rig '{}'", opt.rig));
      exit_code = hil::rt::kExitPeerMissing;
    }
    bool rig_check_failed = false;
    for (const auto& c : checks) {
      if (c.passed) continue;
      rig_check_failed = true;
      if (opt.check) fmt::print(stderr, "hil-monitor: --check: {} FAILED: {}\n", c.check, c.text);
    }
    if (opt.check && exit_code == 0) {
      if (rig_check_failed) {
        // A named check failed: that decides even when no interval could be judged.
        fmt::print(stderr, "hil-monitor: --check: checks FAILED\n");
        exit_code = hil::rt::kExitFailed;
      } else if (outputs.checker->intervals_checked() == 0) {
        fmt::print(stderr, "hil-monitor: --check: nothing was checked (no rig statistics)\n");
        exit_code = hil::rt::kExitNotJudged;
      } else if (outputs.checker->any_failed()) {
        fmt::print(stderr, "hil-monitor: --check: checks FAILED\n");
        exit_code = hil::rt::kExitFailed;
      }
    }
    return exit_code;
  }

  // The final report (stdout, --report-json) and the exit code.
  int finish(const char* ended_by, double cpu_start_s) {
    RunFigures f;
    f.ended_by = ended_by;
    f.elapsed_s = static_cast<double>(hil::rt::monotonic_ns() - start_ns) / 1e9;
    f.cpu_s = cpu_seconds() - cpu_start_s;
    f.dds_lost = dds.subscriber->dds_samples_lost();
    f.rig_checks = rig_checks(ended_by);
    int exit_code = hil::rt::kExitOk;
    if (outputs.recorder && !close_recording()) exit_code = hil::rt::kExitRuntimeError;
    fmt::print("{}", report_text(f));
    std::fflush(stdout);
    if (outputs.report_file.is_open() && !write_report_json(f)) {
      exit_code = hil::rt::kExitRuntimeError;
    }
    return verdict(exit_code, f.rig_checks);
  }
};

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"hil-monitor: receive HIL rig telemetry over DDS (topic hil_telemetry)"};
  add_options(app, opt);
  if (const int rc = hil::rt::parse_command_line(app, argc, argv); rc >= 0) return rc;
  if (opt.check && opt.checks_file.empty()) {
    fmt::print(stderr, "hil-monitor: --check needs --checks FILE\n");
    return hil::rt::kExitUsage;
  }
  // Before DDS starts its threads (they keep the malloc arena they start on).
  reserve_heap(opt, "");
  // Before anything that takes time or starts a thread (DDS), so that SIGINT/SIGTERM always end
  // with a report.
  hil::rt::StopSignals stop_signals;
  if (const int rc = apply_dds_config(opt); rc >= 0) return rc;
  Outputs outputs;
  if (const int rc = open_outputs(opt, outputs); rc >= 0) return rc;
  DdsEndpoints dds;
  if (const int rc = open_dds(opt, outputs.checker != nullptr, dds); rc >= 0) return rc;
  const double cpu_start_s = cpu_seconds();
  try {
    MonitorRun run(opt, outputs, dds);
    // Again after start-up: the reserve must be free on top of what start-up took from it.
    reserve_heap(opt, "after start-up: ");
    const char* ended_by = run.receive_until_end(stop_signals);
    return run.finish(ended_by, cpu_start_s);
  } catch (const std::exception& e) {
    fmt::print(stderr, "hil-monitor: DDS error: {}\n", e.what());
    return hil::rt::kExitRuntimeError;
  }
}
