// hil-rig: the real-time process. Emulates a plant, talks to the DUT over a serial link, publishes
// telemetry over DDS and prints what the run showed.
#include <signal.h>
#include <unistd.h>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "hil/link/can_bus_load.hpp"
#include "hil/link/can_frame_log.hpp"
#include "hil/link/can_link.hpp"
#include "hil/link/frame_codec.hpp"
#include "hil/link/framed_link.hpp"
#include "hil/link/serial_port.hpp"
#include "hil/monitor/rig_topics_writer.hpp"
#include "hil/monitor/telemetry_publisher.hpp"
#include "hil/plant/config_error.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rig/bench_timing.hpp"
#include "hil/rig/cycle_counter_task.hpp"
#include "hil/rig/dut_process.hpp"
#include "hil/rig/rig_loop.hpp"
#include "hil/rig/rig_report.hpp"
#include "hil/rig/systemd_notifier.hpp"
#include "hil/rig/telemetry_pump.hpp"
#include "hil/rt/clock.hpp"
#include "hil/rt/cyclictest_format.hpp"
#include "hil/rt/heap_reserve.hpp"
#include "hil/rt/periodic_loop.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct Options {
  std::string rig_name = "rig";
  std::string plant = "rwp";
  std::string plant_config;  // default: config/plants/<plant>.toml found next to the binary
  std::optional<double> initial_angle_deg;
  std::string link = "pty";
  std::string device;
  // --link can (docs/can.md)
  std::string can_iface = "vcan0";
  uint32_t can_id_base = hil::link::kCanIdBaseDefault;
  bool can_fd = false;
  uint32_t can_bitrate = 500000;   // for the bus-load estimate (the interface is set with ip)
  uint32_t can_data_bitrate = 0;   // CAN FD data phase; 0 = no bit-rate switch
  double can_dut_rate_hz = 200.0;  // expected actuator frame rate of the DUT, for the estimate
  std::string can_log;
  int baud = 921600;  // 1 kHz sensor frames need ~280 kbaud; see docs/protocol.md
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
  hil::rt::OverrunPolicy overrun_policy = hil::rt::OverrunPolicy::kCatchUp;
  std::string report_json;
  std::string histogram_file;  // the loop's wake-up latency histogram in cyclictest's format
  bool quiet = false;
  double debug_stall_after_s = -1;  // test hook for the systemd watchdog (hidden option)
  double debug_leak_kib_per_s = 0;  // test hook for the soak's leak check (hidden option)
  int heap_reserve_mib = 32;        // covers a full writer history (10 000 samples, ~1.5 KiB each)
};

// The soak's leak check must be able to fail: --debug-leak-kib-per-s makes the main thread (not
// the loop thread) allocate, touch and keep memory at a steady rate while the run lasts.
class DebugLeak {
 public:
  explicit DebugLeak(double kib_per_s)
      : kib_per_s_(kib_per_s), start_ns_(hil::rt::monotonic_ns()) {}
  void tick() {
    if (kib_per_s_ <= 0) return;
    const double due_kib =
        kib_per_s_ * static_cast<double>(hil::rt::monotonic_ns() - start_ns_) / 1e9;
    while (static_cast<double>(leaked_kib_) + 1 <= due_kib) {
      auto block = std::make_unique<char[]>(1024);
      std::memset(block.get(), 0x5a, 1024);  // resident, not just reserved
      blocks_.push_back(std::move(block));
      ++leaked_kib_;
    }
  }
  uint64_t leaked_kib() const { return leaked_kib_; }

 private:
  double kib_per_s_;
  int64_t start_ns_;
  uint64_t leaked_kib_ = 0;
  std::vector<std::unique_ptr<char[]>> blocks_;
};

// The plant's default preset (the registry's search: working directory, build tree, install).
std::string find_plant_config(const std::string& plant) {
  return hil::plant::find_default_preset(hil::plant::find_plant(plant)).string();
}

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

int run(const Options& opt) {
  // Before DDS and the rig's threads start (threads keep the malloc arena they start on).
  if (opt.heap_reserve_mib > 0) {
    spdlog::info("{}", hil::rt::reserve_heap(static_cast<std::size_t>(opt.heap_reserve_mib) << 20));
  }
  const sigset_t signals = stop_signals();
  // Threads created from here on inherit the blocked mask; only main() takes the signals.
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  const std::string plant_config =
      opt.plant_config.empty() ? find_plant_config(opt.plant) : opt.plant_config;
  auto params = hil::plant::load_rwp_params(plant_config);
  if (opt.initial_angle_deg) params.initial_state[0] = *opt.initial_angle_deg * kDegToRad;
  hil::plant::ReactionWheelPendulum plant(params);

  const double loop_rate_hz = params.rate_hz;
  const auto divider = [&](double rate_hz, const char* name) {
    const double d = loop_rate_hz / rate_hz;
    if (rate_hz <= 0 || d < 1.0 || std::abs(d - std::round(d)) > 1e-9) {
      throw std::runtime_error(
          fmt::format("--{} {} Hz: must divide the plant rate {} Hz (allowed: {} / N, N >= 1)",
                      name, rate_hz, loop_rate_hz, loop_rate_hz));
    }
    return static_cast<uint32_t>(std::lround(d));
  };

  // The link: a pty whose slave the DUT opens, or a real serial device.
  std::unique_ptr<hil::link::DutLink> link;
  std::unique_ptr<hil::link::CanFrameLog> can_log;
  hil::link::CanLink* can_link = nullptr;
  if (opt.link == "can") {
    if (!opt.can_log.empty())
      can_log = std::make_unique<hil::link::CanFrameLog>(opt.can_log, opt.can_iface);
    hil::link::CanLinkConfig cc;
    cc.iface = opt.can_iface;
    cc.id_base = opt.can_id_base;
    cc.fd = opt.can_fd;
    cc.bitrate_switch = opt.can_fd && opt.can_data_bitrate > 0;
    cc.log = can_log.get();
    auto c = std::make_unique<hil::link::CanLink>(cc);
    can_link = c.get();
    link = std::move(c);
    // What the configured frame rates need on the bus, worst-case bit stuffing included.
    hil::link::CanTrafficConfig tc;
    tc.format = opt.can_fd ? hil::link::CanFormat::kFd : hil::link::CanFormat::kClassic;
    tc.sensor_channels = std::min(plant.sensor_count(), hil::link::kMaxChannels);
    tc.sensor_rate_hz = opt.sensor_rate_hz;
    tc.actuator_channels = std::min(plant.actuator_count(), hil::link::kMaxChannels);
    tc.actuator_rate_hz = opt.can_dut_rate_hz;
    tc.bitrate = opt.can_bitrate;
    tc.data_bitrate = opt.can_data_bitrate;
    const auto load = hil::link::estimate_can_bus_load(tc);
    for (const auto& st : load.streams) {
      spdlog::info(
          "CAN {}: {:.0f} msg/s x {} bits{} = {:.1f} % of the bus", st.name, st.messages_per_s,
          st.bits.nominal_bits,
          st.bits.data_bits > 0 ? fmt::format(" + {} data-phase bits", st.bits.data_bits) : "",
          st.bus_time_per_s * 100);
    }
    if (load.load > 0.7) {
      spdlog::warn(
          "CAN bus load {:.1f} % at {} bit/s{} (worst-case stuffing): above 70 %, frames will "
          "queue and drop on a real bus",
          load.load * 100, opt.can_bitrate,
          opt.can_fd
              ? fmt::format(", data {} bit/s", tc.data_bitrate ? tc.data_bitrate : opt.can_bitrate)
              : "");
    } else {
      spdlog::info("CAN bus load {:.1f} % at {} bit/s{} (worst-case stuffing)", load.load * 100,
                   opt.can_bitrate,
                   opt.can_fd ? fmt::format(", data {} bit/s",
                                            tc.data_bitrate ? tc.data_bitrate : opt.can_bitrate)
                              : "");
    }
  } else if (opt.link == "pty") {
    link =
        std::make_unique<hil::link::FramedLink>(hil::link::SerialPort::create_pty_master(opt.baud));
    if (!opt.pty_link.empty()) {
      fs::remove(opt.pty_link);
      fs::create_symlink(std::string(link->name()), opt.pty_link);
    }
  } else {
    link = std::make_unique<hil::link::FramedLink>(
        hil::link::SerialPort::open_device(opt.device, opt.baud));
  }
  const std::string link_path(link->name());
  if (opt.link != "can") {
    // A UART moves baud/10 bytes per second (8N1). A pty has no line rate, so this only matters on
    // a real board, but say it either way: a link too slow for the frame rate queues and drops.
    hil::link::SensorFrame probe;
    probe.channel_count = static_cast<uint8_t>(plant.sensor_count());
    std::array<uint8_t, hil::link::kMaxEncodedFrameSize> buf{};
    const double bytes_per_s =
        opt.sensor_rate_hz * static_cast<double>(hil::link::encode_frame(probe, buf)) + 10.0 * 20.0;
    const double load = bytes_per_s / (opt.baud / 10.0);
    if (load > 0.7) {
      spdlog::warn(
          "link load {:.0f} % of {} baud for {:.0f} sensor frames/s{}", load * 100, opt.baud,
          opt.sensor_rate_hz,
          opt.link == "pty" ? " (a pty has no line rate: harmless here, not on a real UART)" : "");
    } else {
      spdlog::info("link load {:.0f} % of {} baud", load * 100, opt.baud);
    }
  }

  hil::rig::RigLoopConfig lc;
  lc.plant_step_s = 1.0 / loop_rate_hz;
  lc.sensor_divider = divider(opt.sensor_rate_hz, "sensor-rate-hz");
  lc.telemetry_divider = divider(opt.telemetry_rate_hz, "telemetry-rate-hz");
  lc.dut_timeout_ns = static_cast<int64_t>(opt.dut_timeout_ms * 1e6);
  lc.wait_for_dut_ns = static_cast<int64_t>(opt.wait_for_dut_s * 1e9);
  lc.zero_duty_when_silent = opt.on_dut_silent == "zero";
  lc.settle_window_start_s = opt.duration_s / 2.0;
  const auto& judged = hil::plant::find_plant(opt.plant).judged;
  lc.judged = judged.value;
  lc.judged_threshold = judged.default_threshold;
  // --duration 0: run until SIGINT/SIGTERM (the systemd service).
  lc.max_plant_steps = static_cast<uint64_t>(std::llround(opt.duration_s * loop_rate_hz));

  // Telemetry: DDS publisher on a non-RT thread.
  std::unique_ptr<hil::monitor::TelemetryPublisher> publisher;
  if (!opt.no_telemetry) {
    if (!opt.dds_config.empty()) hil::monitor::TelemetryPublisher::use_dds_config(opt.dds_config);
    publisher = std::make_unique<hil::monitor::TelemetryPublisher>(opt.rig_name);
    if (opt.wait_for_monitor_s > 0) {
      const bool seen = publisher->wait_for_reader(
          std::chrono::milliseconds(static_cast<int64_t>(opt.wait_for_monitor_s * 1000)));
      if (seen) {
        spdlog::info("telemetry reader matched");
      } else {
        spdlog::warn("no telemetry reader after {:.1f} s; running anyway", opt.wait_for_monitor_s);
      }
    }
  }
  // Timing and link statistics, events and status (monitor/idl/rig_topics.idl) on the same
  // participant; destroyed before the publisher that owns the participant.
  std::unique_ptr<hil::monitor::RigTopicsWriter> rig_topics;
  if (publisher) {
    rig_topics = std::make_unique<hil::monitor::RigTopicsWriter>(publisher->participant(),
                                                                 opt.rig_name, "rig");
  }
  auto telemetry_queue = std::make_unique<hil::rig::TelemetryQueue>();
  auto event_queue = std::make_unique<hil::rig::EventQueue>();
  auto link_queue = std::make_unique<hil::rig::LinkQueue>();
  hil::rig::TelemetryPump pump(*telemetry_queue, *event_queue, publisher.get());
  pump.attach_rig_topics(rig_topics.get(), link_queue.get());

  auto task = std::make_unique<hil::rig::RigLoop>(lc, plant, *link, *telemetry_queue, *event_queue);
  // The loop's log records and 1 Hz timing snapshots leave through lock-free queues too.
  auto rt_log = std::make_unique<hil::rt::RtLog>();
  auto timing_queue = std::make_unique<hil::rig::TimingQueue>();
  task->attach_rt_log(rt_log.get());
  task->attach_timing_queue(timing_queue.get());
  task->attach_link_queue(link_queue.get());
  pump.attach_rt_log(rt_log.get());
  pump.attach_timing_queue(timing_queue.get());
  hil::rt::LoopConfig loop_config;
  loop_config.period_ns = static_cast<int64_t>(std::llround(1e9 / loop_rate_hz));
  loop_config.overrun_policy = opt.overrun_policy;
  loop_config.thread.priority = opt.priority;
  loop_config.thread.policy = opt.policy == "rr"         ? hil::rt::SchedPolicy::kRr
                              : opt.policy == "deadline" ? hil::rt::SchedPolicy::kDeadline
                              : opt.policy == "other"    ? hil::rt::SchedPolicy::kOther
                                                         : hil::rt::SchedPolicy::kFifo;
  // SCHED_DEADLINE: the whole period as deadline, half of it as the runtime budget.
  loop_config.thread.dl_period_ns = loop_config.thread.dl_deadline_ns =
      static_cast<int64_t>(std::llround(1e9 / loop_rate_hz));
  loop_config.thread.dl_runtime_ns = loop_config.thread.dl_period_ns / 2;
  hil::rt::CpuDmaLatencyHold dma_latency;
  if (opt.cpu_dma_latency_us >= 0) spdlog::info("rt: {}", dma_latency.hold(opt.cpu_dma_latency_us));
  loop_config.thread.cpu = opt.cpu;
  // The loop runs the task through a cycle counter that the systemd watchdog thread reads.
  hil::rig::CycleCounterTask counted(
      *task,
      opt.debug_stall_after_s < 0 ? -1 : static_cast<int64_t>(opt.debug_stall_after_s * 1e9));
  hil::rig::SystemdNotifier notifier([&counted] { return counted.cycles(); });
  auto loop = std::make_unique<hil::rt::PeriodicLoop>(loop_config, counted);
  task->attach_loop_stats(&loop->stats());

  hil::rig::DutProcess dut;
  // Status and start/stop events come from this (non-RT) thread; the writer is thread-safe.
  const auto publish_status = [&](const char* state, bool rt_granted) {
    if (!rig_topics) return;
    hil::monitor::RigStatusSample st;
    st.rig_time_ns = hil::rt::monotonic_ns();
    hil::monitor::set_fixed(st.state, state);
    std::array<char, 64> host{};
    gethostname(host.data(), host.size() - 1);
    hil::monitor::set_fixed(st.host, host.data());
    st.pid = static_cast<int32_t>(getpid());
    hil::monitor::set_fixed(st.plant, opt.plant);
    hil::monitor::set_fixed(st.link, opt.link);
    hil::monitor::set_fixed(st.link_path, link_path);
    hil::monitor::set_fixed(st.dut_command, opt.dut_cmd);
    st.loop_rate_hz = loop_rate_hz;
    st.sensor_rate_hz = opt.sensor_rate_hz;
    st.telemetry_rate_hz = opt.telemetry_rate_hz;
    st.duration_s = opt.duration_s;
    st.rt_fully_granted = rt_granted;
    rig_topics->publish(st);
  };
  const auto publish_event = [&](const char* kind, const std::string& text) {
    if (!rig_topics) return;
    hil::monitor::EventSample e;
    e.time_ns = hil::rt::monotonic_ns();
    hil::monitor::set_fixed(e.kind, kind);
    hil::monitor::set_fixed(e.text, text);
    rig_topics->publish(e);
  };
  pump.set_fifo_priority(opt.publisher_priority);
  const std::string pump_grant = pump.start();
  if (opt.publisher_priority > 0) {
    if (pump_grant.empty()) {
      spdlog::info("rt: telemetry publisher thread at SCHED_FIFO {}", opt.publisher_priority);
    } else {
      spdlog::warn(
          "rt: telemetry publisher thread SCHED_FIFO {} not granted ({}); it runs at "
          "SCHED_OTHER",
          opt.publisher_priority, pump_grant);
    }
  }
  loop->start();
  for (const auto& note : loop->grant().notes) spdlog::info("rt: {}", note);
  if (!loop->grant().fully_granted()) {
    if (opt.require_rt) {
      loop->stop();
      pump.stop();
      spdlog::error(
          "--require-rt: real-time configuration not fully granted (see above); refusing to run");
      return 4;
    }
    spdlog::warn(
        "real-time configuration not fully granted: timing figures of this run are not real-time");
  }
  if (!opt.dut_cmd.empty()) {
    dut.start(opt.dut_cmd, link_path);
    spdlog::info("DUT started: {} (pid {})", dut.command(), dut.pid());
  } else {
    spdlog::info("waiting for a DUT on {}", opt.pty_link.empty() ? link_path : opt.pty_link);
  }
  publish_status("running", loop->grant().fully_granted());
  publish_event("rig_start",
                fmt::format("rig '{}' started: plant {}, link {} {}, {} Hz loop", opt.rig_name,
                            opt.plant, opt.link, link_path, loop_rate_hz));
  if (notifier.enabled()) {
    const std::string status = fmt::format("rig '{}' cycling at {:.0f} Hz, link {}", opt.rig_name,
                                           loop_rate_hz, link_path);
    if (notifier.notify_ready_when_cycling(std::chrono::seconds(5), status)) {
      spdlog::info("systemd: READY=1 sent; watchdog ping every {} us",
                   notifier.watchdog_ping_period().count());
    } else {
      spdlog::error("systemd: the loop did not cycle within 5 s; READY=1 not sent");
    }
  }

  // Again after start-up: the reserve must be free on top of what start-up took from it.
  if (opt.heap_reserve_mib > 0) {
    spdlog::info("after start-up: {}",
                 hil::rt::reserve_heap(static_cast<std::size_t>(opt.heap_reserve_mib) << 20));
  }

  // Wait for the end of the run, or a signal. A second signal kills at once (default action).
  bool interrupted = false;
  const timespec tick = hil::rt::to_timespec(20'000'000);
  const int64_t hard_deadline =
      opt.duration_s == 0
          ? INT64_MAX
          : hil::rt::monotonic_ns() +
                static_cast<int64_t>((opt.duration_s * 2 + opt.wait_for_dut_s + 10) * 1e9);
  DebugLeak leak(opt.debug_leak_kib_per_s);
  while (!task->finished()) {
    leak.tick();
    const int sig = sigtimedwait(&signals, nullptr, &tick);
    if (sig == SIGINT || sig == SIGTERM) {
      spdlog::warn("signal {} received: stopping at the next cycle boundary", sig);
      interrupted = true;
      signal(SIGINT, SIG_DFL);
      signal(SIGTERM, SIG_DFL);
      pthread_sigmask(SIG_UNBLOCK, &signals, nullptr);
      break;
    }
    if (hil::rt::monotonic_ns() > hard_deadline) {
      spdlog::error("run did not finish in time (plant stepping far slower than real time?)");
      break;
    }
  }
  if (leak.leaked_kib() > 0)
    spdlog::warn("--debug-leak-kib-per-s: leaked {} KiB", leak.leaked_kib());
  notifier.notify_stopping(interrupted ? "stopping on signal" : "run finished");
  counted.release_stall();
  loop->stop();
  // The loop thread is joined: this thread may now produce the final sample.
  const int64_t end_ns = hil::rt::monotonic_ns();
  telemetry_queue->try_push(task->make_sample(end_ns, true));
  pump.stop();
  publish_event("rig_stop", interrupted ? "stopped by a signal" : "run finished");
  publish_status("stopped", loop->grant().fully_granted());
  if (!opt.dut_cmd.empty()) spdlog::info("DUT {}", dut.stop());
  if (!opt.pty_link.empty()) fs::remove(opt.pty_link);

  hil::rig::RunDescription run;
  run.rig_name = opt.rig_name;
  run.plant = opt.plant;
  run.plant_config = plant_config;
  run.judged_quantity = judged.name;
  run.judged_unit = judged.report_unit;
  run.judged_report_scale = judged.report_scale;
  run.link = opt.link;
  run.link_path = link_path;
  run.dut_command = dut.command();
  run.duration_s = opt.duration_s;
  run.loop_rate_hz = loop_rate_hz;
  run.sensor_rate_hz = opt.sensor_rate_hz;
  run.telemetry_rate_hz = opt.telemetry_rate_hz;
  run.initial_angle_rad = params.initial_state[0];
  run.rt_notes = loop->grant().notes;
  run.rt_fully_granted = loop->grant().fully_granted();
  run.loop_thread_id = loop->grant().thread_id;
  hil::rig::TelemetryFigures tf;
  tf.enabled = publisher != nullptr;
  tf.pushed = task->results().telemetry_pushed;
  tf.queue_drops = telemetry_queue->drops();
  if (publisher) {
    tf.published = publisher->published();
    tf.publish_errors = publisher->errors();
  }
  auto report = hil::rig::make_report(run, task->results(), loop->stats(), link->stats(), tf,
                                      pump.events(), lc);
  report["interrupted"] = interrupted;
  const hil::rt::HeapFigures heap = hil::rt::heap_figures();
  report["heap"] = {{"reserve_bytes", static_cast<uint64_t>(opt.heap_reserve_mib) << 20},
                    {"heap_bytes", heap.heap_bytes},
                    {"in_use_bytes", heap.in_use_bytes},
                    {"mmap_bytes", heap.mmap_bytes}};
  if (can_link != nullptr) {
    if (can_log) can_log->close();
    const auto& c = can_link->can_stats();
    report["can"] = {{"iface", opt.can_iface},
                     {"id_base", opt.can_id_base},
                     {"fd", opt.can_fd},
                     {"bitrate", opt.can_bitrate},
                     {"messages_sent", c.messages_sent},
                     {"messages_received", c.messages_received},
                     {"enobufs", c.enobufs},
                     {"tx_retries", c.tx_retries},
                     {"tx_queue_full", c.tx_queue_full},
                     {"kernel_rx_drops", c.kernel_rx_drops},
                     {"timestamp_fallbacks", c.timestamp_fallbacks},
                     {"implausible_seq", c.implausible_seq},
                     {"error_frames", c.error_frames},
                     {"bus_off", c.bus_off},
                     {"error_passive", c.error_passive},
                     {"error_warning", c.error_warning},
                     {"back_to_error_active", c.back_to_error_active},
                     {"arbitration_lost", c.arbitration_lost},
                     {"controller_problems", c.controller_problems},
                     {"rx_overflow", c.rx_overflow},
                     {"tx_overflow", c.tx_overflow},
                     {"protocol_violations", c.protocol_violations},
                     {"ack_errors", c.ack_errors},
                     {"transceiver_errors", c.transceiver_errors},
                     {"tx_timeouts", c.tx_timeouts},
                     {"bus_errors", c.bus_errors},
                     {"restarts", c.restarts},
                     {"netdown", c.netdown},
                     {"rebinds", c.rebinds},
                     {"log_drops", c.log_drops},
                     {"log_written", can_log ? can_log->written() : 0},
                     {"log_queue_drops", can_log ? can_log->drops() : 0},
                     {"decode",
                      {{"messages_in", c.decode.messages_in},
                       {"frames_ok", c.decode.frames_ok},
                       {"unknown_id", c.decode.unknown_id},
                       {"length_errors", c.decode.length_errors},
                       {"version_errors", c.decode.version_errors},
                       {"value_errors", c.decode.value_errors},
                       {"incomplete", c.decode.incomplete}}}};
    if (!opt.quiet) {
      std::cout << fmt::format(
          "CAN {}: {} messages sent, {} received, {} error frames (bus-off {}, error-passive {}, "
          "arbitration lost {}, ACK {}), unknown IDs {}, length {}, value {}, implausible seq {}, "
          "incomplete {}, ENOBUFS {}\n",
          opt.can_iface, c.messages_sent, c.messages_received, c.error_frames, c.bus_off,
          c.error_passive, c.arbitration_lost, c.ack_errors, c.decode.unknown_id,
          c.decode.length_errors, c.decode.value_errors, c.implausible_seq, c.decode.incomplete,
          c.enobufs);
    }
  }
  if (!opt.quiet) std::cout << hil::rig::report_to_text(report) << std::flush;
  if (!opt.histogram_file.empty()) {
    const auto& ls = loop->stats();
    std::ofstream out(opt.histogram_file);
    const std::array columns = {hil::rt::histogram_column(ls.wakeup_latency, ls.overflow_cycles,
                                                          ls.overflow_cycles_recorded)};
    hil::rt::write_cyclictest_histogram(out, columns);
    if (!out) throw std::runtime_error("cannot write --histogram-file " + opt.histogram_file);
  }
  if (!opt.report_json.empty()) {
    std::ofstream out(opt.report_json);
    if (!out) throw std::runtime_error("cannot write --report-json " + opt.report_json);
    out << report.dump(2) << "\n";
  }
  return 0;
}

// --overrun-policy NAME: checked against the policies' names (the error lists them), then
// stored as the policy itself.
void add_overrun_policy_option(CLI::App& app, hil::rt::OverrunPolicy& target,
                               const std::string& description) {
  const auto& names = hil::rt::overrun_policy_names();
  app.add_option_function<std::string>(
         "--overrun-policy",
         [&target, &names](const std::string& name) { target = names.at(name); },
         description + " [default: " + hil::rt::to_string(target) + "]")
      ->check(CLI::IsMember(names));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-rig: real-time plant emulator for hardware-in-the-loop tests"};
  Options opt;
  app.add_option("--rig-name", opt.rig_name, "name of this rig on the DDS domain");
  app.add_option("--plant", opt.plant, "plant model")->check(CLI::IsMember({"rwp"}));
  app.add_option("--plant-config", opt.plant_config,
                 "plant TOML (default config/plants/<plant>.toml)")
      ->check(CLI::ExistingFile);
  app.add_option("--initial-angle-deg", opt.initial_angle_deg,
                 "override the initial angle from upright, deg")
      ->check(CLI::Range(-180.0, 180.0));
  app.add_option("--link", opt.link,
                 "DUT link: pty (a pseudo-terminal the DUT opens), serial or can (SocketCAN)")
      ->check(CLI::IsMember({"pty", "serial", "can"}));
  app.add_option("--can-iface", opt.can_iface,
                 "--link can: SocketCAN interface ({tty} in --dut-cmd becomes this name)");
  app.add_option("--can-id-base", opt.can_id_base,
                 "--link can: first of the 16 standard IDs (multiple of 16, 0..0x7F0)")
      ->check(CLI::Range(0u, 0x7F0u));
  app.add_flag("--can-fd", opt.can_fd, "--link can: send CAN FD frames (interface MTU 72)");
  app.add_option("--can-bitrate", opt.can_bitrate,
                 "--link can: the bus's bitrate, bit/s, for the bus-load estimate")
      ->check(CLI::Range(10000u, 1000000u));
  app.add_option("--can-data-bitrate", opt.can_data_bitrate,
                 "--link can --can-fd: data-phase bitrate, bit/s (0 = no bit-rate switch)")
      ->check(CLI::Range(0u, 12000000u));
  app.add_option("--can-dut-rate-hz", opt.can_dut_rate_hz,
                 "--link can: the DUT's actuator frame rate, Hz, for the bus-load estimate")
      ->check(CLI::Range(0.0, 100000.0));
  app.add_option(
      "--can-log", opt.can_log,
      "--link can: write every CAN message sent and received to this file (candump -l format)");
  app.add_option("--device", opt.device, "serial device for --link serial");
  app.add_option("--baud", opt.baud, "baud rate")->check(CLI::PositiveNumber);
  app.add_option("--dut-cmd", opt.dut_cmd,
                 "command that starts the DUT; {tty} is replaced by the link path");
  app.add_option("--pty-link", opt.pty_link,
                 "create this symlink to the pty slave (for a DUT started elsewhere)");
  app.add_option("--duration", opt.duration_s, "plant time to run, s (0 = until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--wait-for-dut", opt.wait_for_dut_s,
                 "hold the plant until the DUT answers, at most this long, s (0 = start at once)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--wait-for-monitor", opt.wait_for_monitor_s,
                 "wait up to this long for a telemetry reader before starting, s")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--sensor-rate-hz", opt.sensor_rate_hz,
                 "sensor frame rate, Hz (divides the plant rate)");
  app.add_option("--telemetry-rate-hz", opt.telemetry_rate_hz,
                 "telemetry rate, Hz (divides the plant rate)");
  app.add_option("--dut-timeout-ms", opt.dut_timeout_ms,
                 "no actuator frame for this long = DUT silent, ms")
      ->check(CLI::Range(1.0, 60000.0));
  app.add_option("--on-dut-silent", opt.on_dut_silent, "PWM when the DUT is silent: zero or hold")
      ->check(CLI::IsMember({"zero", "hold"}));
  app.add_option("--dds-config", opt.dds_config,
                 "Cyclone DDS XML configuration (sets CYCLONEDDS_URI)")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-telemetry", opt.no_telemetry, "do not publish telemetry over DDS");
  app.add_option("--priority", opt.priority, "SCHED_FIFO priority of the loop thread")
      ->check(CLI::Range(1, 99));
  app.add_option("--publisher-priority", opt.publisher_priority,
                 "SCHED_FIFO priority of the telemetry publisher thread, below --priority "
                 "(0 = SCHED_OTHER; for 10 kHz telemetry on a loaded host, docs/monitor.md)")
      ->check(CLI::Range(0, 98));
  app.add_option("--policy", opt.policy,
                 "loop thread policy: fifo, rr, deadline (runtime = period/2) or other")
      ->check(CLI::IsMember({"fifo", "rr", "deadline", "other"}));
  app.add_option("--cpu-dma-latency-us", opt.cpu_dma_latency_us,
                 "hold /dev/cpu_dma_latency at this value during the run (-1 = don't)")
      ->check(CLI::Range(-1, 100000));
  app.add_option("--cpu", opt.cpu, "pin the loop thread to this CPU (-1 = no pinning)")
      ->check(CLI::Range(-1, 1023));
  app.add_flag("--require-rt", opt.require_rt,
               "refuse to run unless SCHED_FIFO, affinity and mlockall are granted");
  add_overrun_policy_option(
      app, opt.overrun_policy,
      "after an overrun: catch-up (run the missed periods late) or skip (drop them)");
  app.add_option("--report-json", opt.report_json, "also write the report as JSON to this file");
  app.add_option("--histogram-file", opt.histogram_file,
                 "write the loop's wake-up latency histogram (1 us bins) in cyclictest's format");
  app.add_flag("--quiet", opt.quiet, "no text report");
  app.add_option("--heap-reserve-mib", opt.heap_reserve_mib,
                 "pre-touched heap kept for DDS buffers and history caches, so that RSS stays flat "
                 "in a long run (0: none)")
      ->check(CLI::Range(0, 1024));
  // Test hook (hidden): the loop thread stalls S seconds after its first cycle, until shutdown, so
  // that tests can check that the systemd watchdog pings stop. Never set this in a service.
  app.add_option("--debug-stall-after", opt.debug_stall_after_s)
      ->group("")
      ->check(CLI::Range(0.0, 1e7));
  // Test hook (hidden): leak memory at this rate, so that tests can check that a soak fails on it.
  app.add_option("--debug-leak-kib-per-s", opt.debug_leak_kib_per_s)
      ->group("")
      ->check(CLI::Range(0.0, 1e5));
  // hil-rig bench-timing: the rig's loop against cyclictest on the same CPU (docs/timing.md).
  hil::rig::BenchTimingOptions bench;
  CLI::App* bench_cmd = app.add_subcommand(
      "bench-timing",
      "run the rig's loop and cyclictest alternately with the same settings; print both");
  bench_cmd->add_option("--rate-hz", bench.rate_hz, "loop rate, Hz")
      ->check(CLI::Range(100.0, 100000.0));
  bench_cmd->add_option("--cpu", bench.cpu, "CPU for both (-1 = no pinning)")
      ->check(CLI::Range(-1, 1023));
  bench_cmd->add_option("--seconds", bench.seconds, "total measuring time, s")
      ->check(CLI::Range(1.0, 86400.0));
  bench_cmd->add_option("--rounds", bench.rounds, "alternations rig/cyclictest")
      ->check(CLI::Range(1, 1000));
  bench_cmd->add_option("--priority", bench.priority, "SCHED_FIFO priority for both")
      ->check(CLI::Range(1, 99));
  bench_cmd->add_option("--fw", bench.fw_path, "hil-fw executable (default: next to hil-rig)");
  bench_cmd->add_option("--cyclictest", bench.cyclictest, "cyclictest executable");
  bench_cmd->add_option("--report-json", bench.report_json, "also write the result as JSON");
  bench_cmd
      ->add_option("--dut-cpu", bench.dut_cpu,
                   "CPU for the firmware and the queue drain (-2: another CPU than --cpu, "
                   "-1: not pinned)")
      ->check(CLI::Range(-2, 1023));
  add_overrun_policy_option(*bench_cmd, bench.overrun_policy,
                            "rig loop after an overrun: skip (as cyclictest: one sample per "
                            "stall) or catch-up (the rig's default: every missed cycle recorded "
                            "late)");
  bench_cmd->add_option("--histogram-file", bench.histogram_file,
                        "write both wake-up histograms in cyclictest's format (rig = thread 0, "
                        "cyclictest = thread 1)");
  // A rig configuration file (the systemd instance's /etc/hil-rig/<instance>.toml): flat TOML whose
  // keys are the long option names above, e.g. dut-cmd = "hil-fw --link {tty}". See
  // config/rig-example.toml.
  app.set_config("--config", "", "read options from this TOML file (keys: the long option names)");
  app.allow_config_extras(CLI::config_extras_mode::error);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const CLI::Option* config = app.get_config_ptr();
    if (config != nullptr && config->count() > 0 && e.get_exit_code() != 0) {
      std::cerr << "hil-rig: in --config " << config->as<std::string>() << ": ";
    }
    return app.exit(e);
  }
  if (*bench_cmd) {
    try {
      bench.plant_config = opt.plant_config.empty() ? find_plant_config("rwp") : opt.plant_config;
      if (bench.fw_path.empty()) {
        bench.fw_path = (fs::read_symlink("/proc/self/exe").parent_path() / "hil-fw").string();
      }
      const auto report = hil::rig::run_bench_timing(bench);
      std::cout << hil::rig::bench_timing_to_text(report);
      if (!bench.report_json.empty()) std::ofstream(bench.report_json) << report.dump(2) << "\n";
      return 0;
    } catch (const std::exception& e) {
      spdlog::error("bench-timing: {}", e.what());
      return 1;
    }
  }
  if (opt.link == "serial" && opt.device.empty()) {
    std::cerr << "hil-rig: --link serial needs --device PATH\n";
    return 2;
  }
  // Under SCHED_DEADLINE the loop outranks every FIFO thread; with OTHER there is no order.
  if (opt.publisher_priority > 0 && (opt.policy == "fifo" || opt.policy == "rr") &&
      opt.publisher_priority >= opt.priority) {
    std::cerr << "hil-rig: --publisher-priority " << opt.publisher_priority
              << " must be below the loop's --priority " << opt.priority << " (allowed 0.."
              << opt.priority - 1 << ")\n";
    return 2;
  }
  try {
    return run(opt);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
