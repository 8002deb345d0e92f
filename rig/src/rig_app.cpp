#include "hil/rig/rig_app.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "debug_leak.hpp"
#include "hil/monitor/telemetry_topic.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rig/can_report.hpp"
#include "hil/rig/histogram_json.hpp"
#include "hil/rig/link_load.hpp"
#include "hil/rig/rig_report.hpp"
#include "hil/rt/clock.hpp"
#include "hil/rt/cyclictest_format.hpp"
#include "hil/rt/exit_codes.hpp"
#include "hil/rt/heap_reserve.hpp"

namespace fs = std::filesystem;

namespace hil::rig {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// N such that rate_hz = loop_rate_hz / N, or an error naming the option.
uint32_t divider(double loop_rate_hz, double rate_hz, const char* option) {
  const double d = loop_rate_hz / rate_hz;
  if (!(rate_hz > 0) || d < 1.0 || std::abs(d - std::round(d)) > 1e-9) {
    throw std::runtime_error(
        fmt::format("--{} {} Hz: must divide the plant rate {} Hz (allowed: {} / N, N >= 1)",
                    option, rate_hz, loop_rate_hz, loop_rate_hz));
  }
  return static_cast<uint32_t>(std::lround(d));
}

rt::SchedPolicy sched_policy(const std::string& name) {
  if (name == "rr") return rt::SchedPolicy::kRr;
  if (name == "deadline") return rt::SchedPolicy::kDeadline;
  if (name == "other") return rt::SchedPolicy::kOther;
  return rt::SchedPolicy::kFifo;
}

void reserve_heap(int mib, const char* when) {
  if (mib <= 0) return;
  spdlog::info("{}{}", when, rt::reserve_heap(static_cast<std::size_t>(mib) << 20));
}

}  // namespace

std::string find_plant_config(const std::string& plant) {
  return plant::find_default_preset(plant::find_plant(plant)).string();
}

RigApp::RigApp(RigOptions options, rt::StopSignals& stop, std::optional<Scenario> scenario)
    : opt_(std::move(options)), stop_signals_(stop) {
  // Before DDS and the rig's threads start (threads keep the malloc arena they start on).
  reserve_heap(opt_.heap_reserve_mib, "");
  if (!opt_.no_telemetry && opt_.heap_reserve_mib > 0 &&
      (static_cast<std::size_t>(opt_.heap_reserve_mib) << 20) <
          monitor::kTelemetryWriterHistoryBytes) {
    spdlog::warn(
        "--heap-reserve-mib {} is below a full telemetry writer history ({} MiB): RSS "
        "will grow when a monitor stalls",
        opt_.heap_reserve_mib, (monitor::kTelemetryWriterHistoryBytes >> 20) + 1);
  }
  plant_config_ = opt_.plant_config.empty() ? find_plant_config(opt_.plant) : opt_.plant_config;
  const plant::PlantEntry& entry = plant::find_plant(opt_.plant);
  plant_ = plant::make_plant(opt_.plant, plant_config_);
  if (opt_.initial_angle_deg) {
    std::vector<double> x0(plant_->state().begin(), plant_->state().end());
    x0.at(entry.initial_angle_state) = *opt_.initial_angle_deg * kDegToRad;
    plant_->reset(x0);
  }
  judged_ = &entry.judged;
  initial_angle_rad_ = plant_->state()[entry.initial_angle_state];
  loop_rate_hz_ = opt_.plant_rate_hz.value_or(1.0 / plant_->nominal_step_s());

  link_ = link::make_link(opt_.link);
  link_path_ = std::string(link_.link->name());
  if (!opt_.pty_link.empty()) pty_link_ = PtyLink(opt_.pty_link, link_path_);
  log_link_load(opt_, plant_->sensor_count(), plant_->actuator_count());

  loop_config_.plant_step_s = 1.0 / loop_rate_hz_;
  loop_config_.sensor_divider = divider(loop_rate_hz_, opt_.sensor_rate_hz, "sensor-rate-hz");
  loop_config_.telemetry_divider =
      divider(loop_rate_hz_, opt_.telemetry_rate_hz, "telemetry-rate-hz");
  loop_config_.dut_timeout_ns = static_cast<int64_t>(opt_.dut_timeout_ms * 1e6);
  loop_config_.wait_for_dut_ns = static_cast<int64_t>(opt_.wait_for_dut_s * 1e9);
  loop_config_.zero_duty_when_silent = opt_.on_dut_silent == "zero";
  loop_config_.settle_window_start_s = opt_.duration_s / 2.0;
  loop_config_.plant_id = entry.id;
  loop_config_.port_table_hash = plant::port_table_hash(entry, *plant_);
  spdlog::info("plant {}: id {}, port table {:#010x} (declared in the rig's heartbeats)",
               entry.name, static_cast<int>(entry.id), loop_config_.port_table_hash);
  loop_config_.judged = judged_->value;
  if (entry.reported.size() > loop_config_.reported.size()) {
    throw std::logic_error("registry: plant " + std::string(entry.name) +
                           " reports more quantities than RigLoopConfig::kMaxReported");
  }
  for (std::size_t i = 0; i < entry.reported.size(); ++i) {
    loop_config_.reported[i] = entry.reported[i].value;
  }
  loop_config_.judged_threshold = opt_.balance_threshold
                                      ? *opt_.balance_threshold / judged_->report_scale
                                      : judged_->default_threshold;
  // --duration 0: run until SIGINT/SIGTERM (the systemd service).
  loop_config_.max_plant_steps =
      static_cast<uint64_t>(std::llround(opt_.duration_s * loop_rate_hz_));

  // Faults and criteria: compiled against the plant and the link before anything runs.
  const bool byte_stream = opt_.link.kind != link::LinkKind::kCan;
  const double threshold = loop_config_.judged_threshold * judged_->report_scale;
  scenario_run_ = std::make_unique<ScenarioRun>(
      std::move(scenario),
      opt_.duration_s > 0 ? default_criteria(opt_.duration_s, threshold)
                          : std::vector<CriterionSpec>{},
      *plant_, *judged_, *link_.link, byte_stream, loop_config_.plant_step_s,
      loop_config_.max_plant_steps);
  dut_path_ = scenario_run_->prepare_link_cut(link_path_, opt_.link.kind == link::LinkKind::kPty);

  open_telemetry();
  wiring_ = std::make_unique<RigLoopWiring>(loop_config_, *plant_, scenario_run_->link());
  wiring_->task().attach_scenario(scenario_run_->hooks());
  pump_ = wiring_->make_pump(publisher_.get());
  pump_->attach_rig_topics(rig_topics_.get());
  pump_->attach_port_table(monitor::make_port_table(
      entry.name, loop_config_.port_table_hash, plant_->state_names(), plant_->sensor_ports(),
      plant_->actuator_ports(), entry.initial_angle_state));
  configure_loop();
}

RigApp::~RigApp() {
  if (started_ && !stopped_) stop(RunEnd::kInterrupted);
}

// Telemetry: a DDS publisher on a non-RT thread, and the rig topics on the same participant.
void RigApp::open_telemetry() {
  if (opt_.no_telemetry) return;
  if (!opt_.dds_config.empty()) monitor::TelemetryPublisher::use_dds_config(opt_.dds_config);
  publisher_ = std::make_unique<monitor::TelemetryPublisher>(opt_.rig_name);
  if (opt_.wait_for_monitor_s > 0) {
    // SIGINT/SIGTERM end the wait (it may be an hour).
    const bool seen = publisher_->wait_for_reader(
        std::chrono::milliseconds(static_cast<int64_t>(opt_.wait_for_monitor_s * 1000)),
        monitor::ReaderInterest::kThisRigOrAllRigs, [this] { return stop_signals_.requested(); });
    if (stop_signals_.requested()) throw InterruptedDuringSetUp();
    if (seen) {
      spdlog::info("telemetry reader matched");
    } else {
      spdlog::warn("no telemetry reader after {:.1f} s; running anyway", opt_.wait_for_monitor_s);
    }
  }
  rig_topics_ =
      std::make_unique<monitor::RigTopicsWriter>(publisher_->participant(), opt_.rig_name, "rig");
}

// The loop thread's scheduling, and the cycle counter the systemd watchdog thread reads.
void RigApp::configure_loop() {
  rt::LoopConfig lc;
  lc.period_ns = static_cast<int64_t>(std::llround(1e9 / loop_rate_hz_));
  lc.overrun_policy = opt_.overrun_policy;
  lc.thread.priority = opt_.priority;
  lc.thread.policy = sched_policy(opt_.policy);
  // SCHED_DEADLINE: the whole period as deadline, half of it as the runtime budget.
  lc.thread.dl_period_ns = lc.thread.dl_deadline_ns = lc.period_ns;
  lc.thread.dl_runtime_ns = lc.period_ns / 2;
  lc.thread.cpu = opt_.cpu;
  if (opt_.cpu_dma_latency_us >= 0)
    spdlog::info("rt: {}", dma_latency_.hold(opt_.cpu_dma_latency_us));
  const auto to_ns = [](double s) { return s < 0 ? int64_t{-1} : static_cast<int64_t>(s * 1e9); };
  counted_ = std::make_unique<CycleCounterTask>(wiring_->task(), to_ns(opt_.debug_stall_after_s),
                                                to_ns(opt_.debug_stall_for_s));
  notifier_ = std::make_unique<SystemdNotifier>([c = counted_.get()] { return c->cycles(); });
  wiring_->make_loop(lc, *counted_);
}

std::optional<RigApp::StartRefusal> RigApp::start() {
  pump_->set_fifo_priority(opt_.publisher_priority);
  const std::string pump_grant = pump_->start();
  if (opt_.publisher_priority > 0) {
    if (pump_grant.empty()) {
      spdlog::info("rt: telemetry publisher thread at SCHED_FIFO {}", opt_.publisher_priority);
    } else {
      spdlog::warn(
          "rt: telemetry publisher thread SCHED_FIFO {} not granted ({}); it runs at "
          "SCHED_OTHER",
          opt_.publisher_priority, pump_grant);
    }
  }
  rt::PeriodicLoop& loop = wiring_->loop();
  loop.start();
  started_ = true;
  for (const auto& note : loop.grant().notes) spdlog::info("rt: {}", note);
  if (!loop.grant().fully_granted()) {
    if (opt_.require_rt) {
      loop.stop();
      pump_->stop();
      stopped_ = true;
      return StartRefusal{
          rt::kExitRtRefused,
          "--require-rt: real-time configuration not fully granted (see above); refusing to run"};
    }
    spdlog::warn(
        "real-time configuration not fully granted: timing figures of this run are not real-time");
  }
  if (!opt_.dut_cmd.empty()) {
    dut_.start(opt_.dut_cmd, dut_path_, plant_config_);
    spdlog::info("DUT started: {} (pid {})", dut_.command(), dut_.pid());
  } else {
    spdlog::info("waiting for a DUT on {}", opt_.pty_link.empty() ? dut_path_ : opt_.pty_link);
  }
  publish_status("running");
  publish_event("rig_start", fmt::format("rig '{}' started: plant {}, link {} {}, {} Hz loop",
                                         opt_.rig_name, opt_.plant, link::to_string(opt_.link.kind),
                                         link_path_, loop_rate_hz_));
  if (notifier_->enabled()) {
    const std::string status = fmt::format("rig '{}' cycling at {:.0f} Hz, link {}", opt_.rig_name,
                                           loop_rate_hz_, link_path_);
    if (notifier_->notify_ready_when_cycling(std::chrono::seconds(5), status)) {
      spdlog::info(
          "systemd: READY=1 sent; watchdog checked every {} us (timeout {} us), ping "
          "thread {}",
          notifier_->watchdog_ping_period().count(), notifier_->watchdog_timeout().count(),
          notifier_->watchdog_thread_note());
    } else {
      // Exit rather than sit in "activating" until TimeoutStartSec=: systemd then restarts the
      // unit (Restart=on-failure) and its start limit ends a rig that can never run.
      stop(RunEnd::kInterrupted);
      return StartRefusal{rt::kExitRuntimeError,
                          "systemd: the loop did not cycle within 5 s of its start; READY=1 not "
                          "sent, the rig exits"};
    }
  }
  // Again after start-up: the reserve must be free on top of what start-up took from it.
  reserve_heap(opt_.heap_reserve_mib, "after start-up: ");
  return std::nullopt;
}

RunEnd RigApp::wait() {
  const int64_t hard_deadline =
      opt_.duration_s == 0
          ? INT64_MAX
          : rt::monotonic_ns() +
                static_cast<int64_t>((opt_.duration_s * 2 + opt_.wait_for_dut_s + 10) * 1e9);
  DebugLeak leak(opt_.debug_leak_kib_per_s);
  RunEnd end = RunEnd::kFinished;
  while (!wiring_->task().finished()) {
    leak.tick();
    if (stop_signals_.wait_ns(20'000'000)) {
      // StopSignals: a second signal kills at once (default action).
      spdlog::warn("signal {} received: stopping at the next cycle boundary",
                   stop_signals_.signal_number());
      end = RunEnd::kInterrupted;
      break;
    }
    if (rt::monotonic_ns() > hard_deadline) {
      spdlog::error("run did not finish in time (plant stepping far slower than real time?)");
      end = RunEnd::kTimedOut;
      break;
    }
  }
  if (leak.leaked_kib() > 0)
    spdlog::warn("--debug-leak-kib-per-s: leaked {} KiB", leak.leaked_kib());
  return end;
}

nlohmann::json RigApp::stop(RunEnd end) {
  const bool interrupted = end == RunEnd::kInterrupted;
  notifier_->notify_stopping(interrupted ? "stopping on signal" : "run finished");
  counted_->release_stall();
  wiring_->loop().stop();
  // The loop thread is joined: this thread may now produce the final sample.
  wiring_->telemetry_queue().try_push(wiring_->task().make_sample(rt::monotonic_ns(), true));
  pump_->stop();
  stopped_ = true;
  publish_event("rig_stop", interrupted ? "stopped by a signal" : "run finished");
  publish_status("stopped");
  if (!opt_.dut_cmd.empty()) {
    dut_status_ = dut_.stop();
    spdlog::info("DUT {}", dut_status_);
  }
  pty_link_.remove();
  return make_run_report(end);
}

nlohmann::json RigApp::make_run_report(RunEnd end) {
  const rt::PeriodicLoop& loop = wiring_->loop();
  RunDescription run;
  run.rig_name = opt_.rig_name;
  run.plant = opt_.plant;
  run.plant_config = plant_config_;
  run.judged_quantity = judged_->name;
  run.judged_unit = judged_->report_unit;
  run.judged_report_scale = judged_->report_scale;
  for (const auto& q : plant::entry_of(*plant_).reported) {
    run.reported.push_back(
        {std::string(q.key), std::string(q.name), std::string(q.unit), q.is_count});
  }
  run.link = link::to_string(opt_.link.kind);
  run.link_path = link_path_;
  run.dut_command = dut_.command();
  run.duration_s = opt_.duration_s;
  run.loop_rate_hz = loop_rate_hz_;
  run.sensor_rate_hz = opt_.sensor_rate_hz;
  run.telemetry_rate_hz = opt_.telemetry_rate_hz;
  run.initial_angle_rad = initial_angle_rad_;
  run.rt_notes = loop.grant().notes;
  run.rt_fully_granted = loop.grant().fully_granted();
  run.loop_thread_id = loop.grant().thread_id;
  TelemetryFigures tf;
  tf.enabled = publisher_ != nullptr;
  tf.pushed = wiring_->task().results().telemetry_pushed;
  tf.queue_drops = wiring_->telemetry_queue().drops();
  if (publisher_) {
    tf.published = publisher_->published();
    tf.publish_errors = publisher_->errors();
  }
  auto report = make_report(run, wiring_->task().results(), loop.stats(), link_.link->stats(), tf,
                            pump_->events(), loop_config_);
  report["interrupted"] = end == RunEnd::kInterrupted;
  const RigLoopResults& r_all = wiring_->task().results();
  report["dut_process"] = {{"command", dut_.command()}, {"status", dut_status_}};
  scenario_run_->add_to_report(report, wiring_->task().results());
  // Bucket counts for the HTML report's histograms (the percentiles are above).
  report["histograms"] = {{"dut_latency", histogram_buckets_json(r_all.dut_latency)},
                          {"dut_period", histogram_buckets_json(r_all.dut_period)},
                          {"wakeup_latency", histogram_buckets_json(loop.stats().wakeup_latency)}};
  // Other rig processes seen with this rig's name on the DDS domain (docs/monitor.md).
  report["name_collisions"] = pump_->name_collisions();
  const rt::HeapFigures heap = rt::heap_figures();
  report["heap"] = {{"reserve_bytes", static_cast<uint64_t>(opt_.heap_reserve_mib) << 20},
                    {"heap_bytes", heap.heap_bytes},
                    {"in_use_bytes", heap.in_use_bytes},
                    {"mmap_bytes", heap.mmap_bytes}};
  const RigLoopResults& r = wiring_->task().results();
  report["dut_plant"] = {{"rig_plant_id", static_cast<int>(loop_config_.plant_id)},
                         {"rig_port_table_hash", loop_config_.port_table_hash},
                         {"dut_plant_id", r.dut_plant_id},
                         {"dut_port_table_hash", r.dut_port_table_hash},
                         {"refused_actuator_frames", r.refused_actuator_frames},
                         {"actuator_channels", plant_->actuator_count()},
                         {"short_actuator_frames", r.short_actuator_frames},
                         {"refused", pump_->events().count(RigEventKind::kDutWrongPlant) > 0}};
  // Who is on the link (docs/protocol.md, heartbeat): the rig itself (looped back), a restarted
  // DUT, two DUTs. A looped-back link or a second DUT fails the run.
  const auto& ev = pump_->events();
  report["dut_peer"] = {{"looped_back", ev.count(RigEventKind::kLinkLoopedBack) > 0},
                        {"second_peer", ev.count(RigEventKind::kDutSecondPeer) > 0},
                        {"restarts", ev.count(RigEventKind::kDutRestarted)},
                        {"uptime_sequences", r.dut_uptime_sequences},
                        {"own_role_heartbeats", r.own_role_heartbeats}};
  if (link_.can != nullptr) {
    if (link_.can_log) link_.can_log->close();
    report["can"] = can_report_json(opt_, link_.can->can_stats(), link_.can_log.get());
  }
  return report;
}

void RigApp::write_histogram(std::ostream& out) const {
  const auto& ls = wiring_->loop().stats();
  const std::array columns = {
      rt::histogram_column(ls.wakeup_latency, ls.overflow_cycles, ls.overflow_cycles_recorded)};
  rt::write_cyclictest_histogram(out, columns);
}

// Status and start/stop events come from the main (non-RT) thread; the writer is thread-safe.
void RigApp::publish_status(const char* state) {
  if (!rig_topics_) return;
  monitor::RigStatusSample st;
  st.rig_time_ns = rt::monotonic_ns();
  monitor::set_fixed(st.state, state);
  std::array<char, 64> host{};
  gethostname(host.data(), host.size() - 1);
  monitor::set_fixed(st.host, host.data());
  st.pid = static_cast<int32_t>(getpid());
  monitor::set_fixed(st.plant, opt_.plant);
  monitor::set_fixed(st.link, std::string(link::to_string(opt_.link.kind)));
  monitor::set_fixed(st.link_path, link_path_);
  monitor::set_fixed(st.dut_command, opt_.dut_cmd);
  st.loop_rate_hz = loop_rate_hz_;
  st.sensor_rate_hz = opt_.sensor_rate_hz;
  st.telemetry_rate_hz = opt_.telemetry_rate_hz;
  st.duration_s = opt_.duration_s;
  st.rt_fully_granted = wiring_->loop().grant().fully_granted();
  rig_topics_->publish(st);
}

void RigApp::publish_event(const char* kind, const std::string& text) {
  if (!rig_topics_) return;
  monitor::EventSample e;
  e.time_ns = rt::monotonic_ns();
  monitor::set_fixed(e.kind, kind);
  monitor::set_fixed(e.text, text);
  rig_topics_->publish(e);
}

}  // namespace hil::rig
