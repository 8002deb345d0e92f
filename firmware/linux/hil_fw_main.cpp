// hil-fw: the reference DUT, host build. The portable controller core (firmware/core) runs behind a
// Linux "HAL": a serial link (a tty, or the pty slave the rig hands over as {tty}) and a 200 Hz
// timer. Fault options let tests make it misbehave on purpose.
#include <poll.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <variant>

#include "hil/fw/rwp_lqr_controller.hpp"
#include "hil/link/framed_link.hpp"
#include "hil/link/serial_port.hpp"
#include "hil/rt/clock.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Options {
  std::string link_path;
  int baud = 115200;
  double rate_hz = 200.0;
  double exit_after_s = 0.0;  // fault: stop answering (exit) after this time; 0 = never
  double rig_timeout_s = 2.0;  // exit when the rig has been silent this long after it spoke
  bool quiet = false;
};

int run(const Options& opt) {
  using hil::rt::monotonic_ns;
  hil::link::FramedLink link(hil::link::SerialPort::open_device(opt.link_path, opt.baud));

  hil::fw::RwpControllerConfig cfg;
  cfg.control_period_s = 1.0 / opt.rate_hz;
  hil::fw::RwpLqrController controller(cfg);

  const int64_t period_ns = static_cast<int64_t>(std::llround(1e9 / opt.rate_hz));
  const int64_t start_ns = monotonic_ns();
  const int64_t heartbeat_period_ns = 100'000'000;
  int64_t next_tick = start_ns + period_ns;
  int64_t next_heartbeat = start_ns;
  int64_t last_rig_frame_ns = 0;
  uint32_t dut_seq = 0, hb_seq = 0;
  bool rig_lost_reported = false;

  auto on_frame = [&](const hil::link::Frame& frame) {
    if (const auto* s = std::get_if<hil::link::SensorFrame>(&frame)) {
      if (s->channel_count >= 2) controller.on_sensor(s->seq, s->counts[0], s->counts[1]);
    }
    last_rig_frame_ns = monotonic_ns();
  };

  while (!g_stop) {
    const int64_t now = monotonic_ns();
    if (opt.exit_after_s > 0 && now - start_ns >= static_cast<int64_t>(opt.exit_after_s * 1e9)) {
      if (!opt.quiet) std::fprintf(stderr, "hil-fw: --exit-after %.3f s reached, exiting\n", opt.exit_after_s);
      return 0;
    }
    if (now >= next_tick) {
      if (controller.has_sensor()) {
        hil::link::ActuatorFrame a;
        a.dut_seq = dut_seq++;
        a.sensor_seq = controller.sensor_seq_used();
        a.channel_count = 1;
        a.duty_q15[0] = hil::link::duty_to_q15(controller.update());
        link.send(a);
      }
      // Keep the phase of the 200 Hz timer, like a hardware timer interrupt would.
      do next_tick += period_ns; while (next_tick <= now);
    }
    if (now >= next_heartbeat) {
      hil::link::Heartbeat hb;
      hb.role = hil::link::Role::kDut;
      hb.seq = hb_seq++;
      hb.uptime_ms = static_cast<uint32_t>((now - start_ns) / 1'000'000);
      link.send(hb);
      next_heartbeat += heartbeat_period_ns;
    }
    if (last_rig_frame_ns != 0 && now - last_rig_frame_ns > static_cast<int64_t>(opt.rig_timeout_s * 1e9)) {
      if (!rig_lost_reported) std::fprintf(stderr, "hil-fw: rig silent for %.1f s, exiting\n", opt.rig_timeout_s);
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
      pollfd pfd{link.port().fd(), POLLIN, 0};
      const timespec timeout = hil::rt::to_timespec(wait_ns);
      ::ppoll(&pfd, 1, &timeout, nullptr);
    }
    link.poll(on_frame);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-fw: reference DUT firmware (reaction-wheel pendulum LQR), host build"};
  Options opt;
  app.add_option("--link", opt.link_path, "serial device or pty slave path")->required();
  app.add_option("--baud", opt.baud, "baud rate")->check(CLI::PositiveNumber);
  app.add_option("--rate-hz", opt.rate_hz, "control rate in Hz")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--exit-after", opt.exit_after_s, "fault injection: exit after this many seconds (0 = never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--rig-timeout", opt.rig_timeout_s, "exit when no frame from the rig for this long, s")
      ->check(CLI::Range(0.01, 3600.0));
  app.add_flag("--quiet", opt.quiet, "no informational messages");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-fw: %s\n", e.what());
    return 1;
  }
}
