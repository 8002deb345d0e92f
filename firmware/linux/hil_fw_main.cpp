// hil-fw: the reference DUT, host build. The portable controller core (firmware/core) runs behind a
// Linux "HAL": a serial link (a tty, or the pty slave the rig hands over as {tty}) and a timer at
// the controller's rate (200 Hz for rwp). The plant registry picks the controller (--plant) and
// configures it from the plant's preset (--plant-config). Fault options let tests make it
// misbehave on purpose.
#include <poll.h>

#include <CLI/CLI.hpp>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "hil/fw/controller.hpp"
#include "hil/link/can_link.hpp"
#include "hil/link/frame_visit.hpp"
#include "hil/link/framed_link.hpp"
#include "hil/link/serial_port.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rt/clock.hpp"
#include "hil/rt/stop_signals.hpp"
#include "hil/rt/thread_config.hpp"

namespace {

// Calls a callable for every frame a DutLink delivers.
template <class OnFrame>
class CallbackHandler final : public hil::link::FrameHandler {
 public:
  explicit CallbackHandler(OnFrame& f) : f_(f) {}
  void on_frame(const hil::link::Frame& frame, int64_t) noexcept override { f_(frame); }

 private:
  OnFrame& f_;
};

struct Options {
  std::string link_path;
  // --link can:IFACE: SocketCAN (docs/can.md) with these settings.
  uint32_t can_id_base = hil::link::kCanIdBaseDefault;
  bool can_fd = false;
  int baud = 921600;  // 1 kHz sensor frames need ~280 kbaud; see docs/protocol.md
  std::string plant = "rwp";
  std::string plant_config;   // default: config/plants/<the plant's preset>, found as hil-rig does
  double rate_hz = 0.0;       // control rate; 0 = the controller's own (rwp: 200 Hz)
  double exit_after_s = 0.0;  // fault: exit this long after the first control output; 0 = never
  uint32_t inject_delay_us = 0;  // fault: send each output this long after computing it
  uint32_t skip_every = 0;       // fault: every Nth control period sends nothing (0 = never)
  double rig_timeout_s = 2.0;    // exit when the rig has been silent this long after it spoke
  // timer: control runs on the DUT's own clock (the control rate), on the newest sensor frame (as
  // an MCU timer interrupt would); sensor: control runs when every Nth sensor frame arrives (N =
  // divider).
  std::string trigger = "timer";
  uint32_t sensor_divider = 5;
  bool quiet = false;
  int priority = 70;  // SCHED_FIFO: an MCU's control loop is deterministic, so is its stand-in
};

int run(const Options& opt, hil::rt::StopSignals& stop) {
  using hil::rt::monotonic_ns;
  if (opt.priority > 0) {
    hil::rt::RtGrant grant;
    hil::rt::ThreadConfig tc;
    tc.priority = opt.priority;
    hil::rt::lock_process_memory(grant);
    hil::rt::apply_to_current_thread(tc, grant);
    if (!grant.fully_granted()) {
      for (const auto& n : grant.notes) std::fprintf(stderr, "hil-fw: rt: %s\n", n.c_str());
    }
  }
  // The link: a serial device / pty slave, or a SocketCAN interface ("can:IFACE").
  std::unique_ptr<hil::link::DutLink> link_owner;
  hil::link::FramedLink* serial = nullptr;
  hil::link::CanLink* can = nullptr;
  if (opt.link_path.rfind("can:", 0) == 0) {
    hil::link::CanLinkConfig cc;
    cc.iface = opt.link_path.substr(4);
    cc.id_base = opt.can_id_base;
    cc.fd = opt.can_fd;
    auto c = std::make_unique<hil::link::CanLink>(cc);
    can = c.get();
    link_owner = std::move(c);
  } else {
    auto f = std::make_unique<hil::link::FramedLink>(
        hil::link::SerialPort::open_device(opt.link_path, opt.baud));
    serial = f.get();
    link_owner = std::move(f);
  }
  hil::link::DutLink& link = *link_owner;
  // The fd to wait on; a serial device's fd changes when it is reopened after a hang-up.
  const auto wait_fd = [&] { return can != nullptr ? can->fd() : serial->port().fd(); };

  // The plant's reference controller, configured from its preset (encoder resolution, ADC
  // calibration); the plant object is only read for its parameters.
  const auto& entry = hil::plant::find_plant(opt.plant);
  const std::filesystem::path preset = opt.plant_config.empty()
                                           ? hil::plant::find_default_preset(entry)
                                           : std::filesystem::path(opt.plant_config);
  const auto plant = entry.make(preset);
  const auto controller_owner =
      entry.make_controller(*plant, opt.rate_hz > 0.0 ? 1.0 / opt.rate_hz : 0.0);
  hil::fw::Controller& controller = *controller_owner;

  const int64_t period_ns = static_cast<int64_t>(std::llround(1e9 * controller.control_period_s()));
  const int64_t start_ns = monotonic_ns();
  const int64_t heartbeat_period_ns = 100'000'000;
  int64_t next_tick = start_ns + period_ns;
  int64_t next_heartbeat = start_ns;
  int64_t last_rig_frame_ns = 0;
  uint32_t dut_seq = 0, hb_seq = 0;
  bool rig_lost_reported = false;
  int64_t first_output_ns = 0;  // the --exit-after clock starts with the first output

  const bool sensor_trigger = opt.trigger == "sensor";
  uint64_t periods = 0;  // control periods so far (for --skip-every)
  auto send_output = [&] {
    ++periods;
    // --skip-every N: the Nth, 2Nth, ... period computes nothing and sends nothing, as a
    // controller that misses its timer would (dut_seq does not advance: no frame is lost).
    if (opt.skip_every > 0 && periods % opt.skip_every == 0) return;
    hil::link::ActuatorFrame a;
    a.dut_seq = dut_seq++;
    a.sensor_seq = controller.sensor_seq_used();
    std::array<double, hil::link::kMaxChannels> duty{};
    const std::size_t n = controller.compute(duty);
    a.channel_count = static_cast<uint8_t>(n);
    for (std::size_t i = 0; i < n; ++i) a.duty_q15[i] = hil::link::duty_to_q15(duty[i]);
    // --inject-delay-us N: the answer leaves N us late (a slow control path). The timer keeps its
    // phase; a delay of a whole period or more also makes periods be skipped.
    if (opt.inject_delay_us > 0) {
      hil::rt::sleep_until_ns(monotonic_ns() + int64_t{opt.inject_delay_us} * 1000);
    }
    link.send(a);
    if (first_output_ns == 0) first_output_ns = monotonic_ns();
  };
  auto on_frame = [&](const hil::link::Frame& frame) {
    hil::link::visit_frame(
        frame,
        hil::link::Overloaded{
            [&](const hil::link::SensorFrame& s) {
              controller.on_sensor(s.seq,
                                   std::span<const int32_t>(s.counts.data(), s.channel_count));
              if (controller.has_sensor() && sensor_trigger && s.seq % opt.sensor_divider == 0) {
                send_output();
              }
            },
            [](const hil::link::ActuatorFrame&) {},
            [](const hil::link::Heartbeat&) {},
        });
    last_rig_frame_ns = monotonic_ns();
  };

  while (!stop.requested()) {  // SIGINT/SIGTERM: looked for once per poll period
    const int64_t now = monotonic_ns();
    if (opt.exit_after_s > 0 && first_output_ns != 0 &&
        now - first_output_ns >= static_cast<int64_t>(opt.exit_after_s * 1e9)) {
      if (!opt.quiet)
        std::fprintf(stderr, "hil-fw: --exit-after %.3f s reached, exiting\n", opt.exit_after_s);
      return 0;
    }
    if (now >= next_tick) {
      if (!sensor_trigger && controller.has_sensor()) send_output();
      // Keep the phase of the control timer, like a hardware timer interrupt would.
      do next_tick += period_ns;
      while (next_tick <= now);
    }
    if (now >= next_heartbeat) {
      hil::link::Heartbeat hb;
      hb.role = hil::link::Role::kDut;
      hb.seq = hb_seq++;
      hb.uptime_ms = static_cast<uint32_t>((now - start_ns) / 1'000'000);
      link.send(hb);
      next_heartbeat += heartbeat_period_ns;
    }
    if (last_rig_frame_ns != 0 &&
        now - last_rig_frame_ns > static_cast<int64_t>(opt.rig_timeout_s * 1e9)) {
      if (!rig_lost_reported)
        std::fprintf(stderr, "hil-fw: rig silent for %.1f s, exiting\n", opt.rig_timeout_s);
      return 3;
    }
    if (link.state() == hil::link::LinkState::kDown && !rig_lost_reported) {
      std::fprintf(stderr, "hil-fw: link %s hung up (rig gone?)\n", opt.link_path.c_str());
      rig_lost_reported = true;
    }
    // Sleep until the next tick or until bytes arrive, whichever is first. A hung-up pty reports
    // POLLHUP at once, so while the link is down sleep a fixed 10 ms instead of spinning.
    const int64_t wait_ns = std::min(next_tick, next_heartbeat) - monotonic_ns();
    if (link.state() == hil::link::LinkState::kDown) {
      hil::rt::sleep_until_ns(monotonic_ns() + 10'000'000);
    } else if (wait_ns > 0) {
      pollfd pfd{wait_fd(), POLLIN, 0};
      const timespec timeout = hil::rt::to_timespec(wait_ns);
      ::ppoll(&pfd, 1, &timeout, nullptr);
    }
    CallbackHandler handler(on_frame);
    link.receive(handler);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-fw: reference DUT firmware (the plant's reference controller), host build"};
  Options opt;
  const std::vector<std::string> plants(hil::plant::plant_names().begin(),
                                        hil::plant::plant_names().end());
  app.add_option("--plant", opt.plant, "plant whose reference controller runs (default rwp)")
      ->check(CLI::IsMember(plants));
  app.add_option("--plant-config", opt.plant_config,
                 "plant TOML the controller is configured from (default "
                 "config/plants/<plant>.toml)");
  app.add_option("--link", opt.link_path,
                 "serial device or pty slave path, or can:IFACE for SocketCAN")
      ->required();
  app.add_option("--can-id-base", opt.can_id_base,
                 "with --link can:IFACE: first of the 16 standard IDs (multiple of 16, 0..0x7F0)")
      ->check(CLI::Range(0u, 0x7F0u));
  app.add_flag("--can-fd", opt.can_fd,
               "with --link can:IFACE: send CAN FD frames (interface MTU 72)");
  app.add_option("--baud", opt.baud, "baud rate")->check(CLI::PositiveNumber);
  app.add_option("--rate-hz", opt.rate_hz, "control rate in Hz (default: the controller's own)")
      ->check(CLI::Range(1.0, 10000.0));
  app.add_option(
         "--exit-after", opt.exit_after_s,
         "fault injection: exit this many seconds after the first control output (0 = never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--inject-delay-us", opt.inject_delay_us,
                 "fault injection: send every actuator frame this many microseconds after "
                 "computing it (a DUT that answers late; 0 = off)")
      ->check(CLI::Range(0u, 1000000u));
  app.add_option("--skip-every", opt.skip_every,
                 "fault injection: every Nth control period sends no actuator frame (a DUT that "
                 "skips periods; 0 = off, N >= 2)")
      ->check(CLI::Range(0u, 1000000u));
  app.add_option("--rig-timeout", opt.rig_timeout_s,
                 "exit when no frame from the rig for this long, s")
      ->check(CLI::Range(0.01, 3600.0));
  app.add_option("--trigger", opt.trigger,
                 "what starts a control period: timer (own clock at the control rate) or sensor "
                 "(every Nth sensor frame)")
      ->check(CLI::IsMember({"timer", "sensor"}));
  app.add_option("--sensor-divider", opt.sensor_divider,
                 "with --trigger sensor: run on every Nth sensor frame")
      ->check(CLI::Range(1u, 1000u));
  app.add_option("--priority", opt.priority, "SCHED_FIFO priority (0 = stay SCHED_OTHER)")
      ->check(CLI::Range(0, 99));
  app.add_flag("--quiet", opt.quiet, "no informational messages");
  CLI11_PARSE(app, argc, argv);
  if (opt.skip_every == 1) {
    std::fprintf(stderr,
                 "hil-fw: --skip-every 1 would skip every period; allowed 0 (off) or >= 2\n");
    return 2;
  }
  hil::rt::StopSignals stop;
  try {
    return run(opt, stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-fw: %s\n", e.what());
    return 1;
  }
}
