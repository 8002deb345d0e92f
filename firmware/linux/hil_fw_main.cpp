// hil-fw: the reference DUT, host build. The portable controller core (firmware/core) runs behind a
// Linux "HAL": a serial link (a tty, or the pty slave the rig hands over as {tty}) and a timer at
// the controller's rate (200 Hz for rwp). The plant registry picks the controller (--plant) and
// configures it from the plant's preset (--plant-config). Fault options let tests make it
// misbehave on purpose.
#include <poll.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "hil/fw/controller.hpp"
#include "hil/link/can_link.hpp"
#include "hil/link/frame_visit.hpp"
#include "hil/link/framed_link.hpp"
#include "hil/link/link_cli.hpp"
#include "hil/link/make_link.hpp"
#include "hil/link/serial_port.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rt/cli_parse.hpp"
#include "hil/rt/clock.hpp"
#include "hil/rt/config_error.hpp"
#include "hil/rt/exit_codes.hpp"
#include "hil/rt/exit_for_exception.hpp"
#include "hil/rt/stop_signals.hpp"
#include "hil/rt/thread_config.hpp"

namespace {

hil::link::LinkOptions serial_link() {
  hil::link::LinkOptions o;
  o.kind = hil::link::LinkKind::kSerial;
  return o;
}

struct Options {
  // --link serial --device PATH (a tty, or the pty slave the rig hands over as {tty}) or
  // --link can --can-iface NAME, spelled as in hil-rig.
  hil::link::LinkOptions link = serial_link();
  std::string plant = "rwp";
  std::string plant_config;   // default: config/plants/<the plant's preset>, found as hil-rig does
  std::string controller;     // one of the plant's reference controllers; empty = its default
  double rate_hz = 0.0;       // control rate; 0 = the controller's own (rwp: 200 Hz)
  double exit_after_s = 0.0;  // fault: exit this long after the first control output; 0 = never
  uint32_t inject_delay_us = 0;  // fault: send each output this long after computing it
  uint32_t skip_every = 0;       // fault: every Nth control period sends nothing (0 = never)
  // A fall cut-off, as a real firmware has: once the controller's tilt estimate exceeds this,
  // every duty is 0 until hil-fw restarts (the scenario library's must_trip). 0 = no cut-off.
  double trip_deg = 0.0;
  // A deliberate defect (mutation testing of the scenario library, docs/scenarios.md): "sign"
  // sends -duty, "half_gain" 0.5 duty, "no_trip" ignores --trip-deg, "no_saturation" wraps a
  // full duty to the other sign; "none" is the reference firmware.
  std::string defect = "none";
  double rig_timeout_s = 2.0;     // exit when the rig has been silent this long after it spoke
  double start_timeout_s = 30.0;  // exit 5 when the rig never spoke this long after start; 0: wait
  // timer: control runs on the DUT's own clock (the control rate), on the newest sensor frame (as
  // an MCU timer interrupt would); sensor: control runs when every Nth sensor frame arrives (N =
  // divider).
  std::string trigger = "timer";
  uint32_t sensor_frames_per_control = 5;
  bool quiet = false;
  int priority = 70;  // SCHED_FIFO: an MCU's control loop is deterministic, so is its stand-in
};

// The old spellings `--link PATH` and `--link can:IFACE` (before hil-fw and hil-rig shared the
// link options) become `--link serial --device PATH` and `--link can --can-iface IFACE`, with a
// note; kept for one release.
std::vector<std::string> rewrite_deprecated_link(int argc, char** argv) {
  std::vector<std::string> out;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    std::string value;
    if (arg == "--link" && i + 1 < argc) {
      value = argv[++i];
    } else if (arg.rfind("--link=", 0) == 0) {
      value = arg.substr(7);
    } else {
      out.push_back(arg);
      continue;
    }
    if (value == "serial" || value == "can" || value == "pty") {
      out.insert(out.end(), {"--link", value});
    } else if (value.rfind("can:", 0) == 0) {
      std::fprintf(stderr,
                   "hil-fw: --link can:IFACE is deprecated; use --link can --can-iface %s\n",
                   value.substr(4).c_str());
      out.insert(out.end(), {"--link", "can", "--can-iface", value.substr(4)});
    } else {
      std::fprintf(stderr, "hil-fw: --link PATH is deprecated; use --device %s\n", value.c_str());
      out.insert(out.end(), {"--link", "serial", "--device", value});
    }
  }
  return out;
}

// SCHED_FIFO and locked memory, as an MCU's deterministic loop; prints what was not granted.
void apply_rt_priority(int priority) {
  hil::rt::RtGrant grant;
  hil::rt::ThreadConfig tc;
  tc.priority = priority;
  hil::rt::lock_process_memory(grant);
  hil::rt::apply_to_current_thread(tc, grant);
  if (!grant.fully_granted()) {
    for (const auto& n : grant.notes) std::fprintf(stderr, "hil-fw: rt: %s\n", n.c_str());
  }
}

// The plant's reference controller, configured from its preset (encoder resolution, ADC
// calibration); the plant object is only read for its parameters.
struct PlantController {
  const hil::plant::PlantEntry& entry;
  std::unique_ptr<hil::plant::Plant> plant;
  std::unique_ptr<hil::fw::Controller> controller;
  uint32_t port_table_hash = 0;
};

PlantController make_plant_controller(const Options& opt) {
  const auto& entry = hil::plant::find_plant(opt.plant);
  const std::filesystem::path preset = opt.plant_config.empty()
                                           ? hil::plant::find_default_preset(entry)
                                           : std::filesystem::path(opt.plant_config);
  auto plant = hil::plant::make_plant(entry.name, preset);
  auto controller = hil::plant::find_controller(entry, opt.controller)
                        .make(*plant, opt.rate_hz > 0.0 ? 1.0 / opt.rate_hz : 0.0);
  const uint32_t hash = hil::plant::port_table_hash(entry, *plant);
  return {entry, std::move(plant), std::move(controller), hash};
}

// --defect no_saturation: the duty scaled to Q15 as duty x 32768 with no clamp, as a firmware
// that trusts its controller's range. A full duty of +1.0 is 32768, which wraps to -32768: full
// drive the other way (the classic Q15 overflow; protocol.md §5.2 scales by 32767 after a clamp).
int16_t q15_without_saturation(double duty) noexcept {
  return static_cast<int16_t>(static_cast<int32_t>(std::lround(duty * 32768.0)));
}

// The firmware's main loop: the control timer (or the sensor trigger), the heartbeat, the
// rig-silence watchdog and the link's input. It is the link's frame handler.
class FirmwareLoop final : public hil::link::FrameHandler {
 public:
  FirmwareLoop(const Options& opt, hil::link::OpenLink& open, const PlantController& pc)
      : opt_(opt),
        open_(open),
        link_(*open.link),
        controller_(*pc.controller),
        plant_id_(pc.entry.id),
        port_table_hash_(pc.port_table_hash),
        sensor_trigger_(opt.trigger == "sensor"),
        trip_limit_rad_(opt.defect == "no_trip" ? 0.0 : opt.trip_deg * std::numbers::pi / 180.0),
        period_ns_(static_cast<int64_t>(std::llround(1e9 * controller_.control_period_s()))),
        start_ns_(hil::rt::monotonic_ns()),
        next_tick_ns_(start_ns_ + period_ns_),
        next_heartbeat_ns_(start_ns_) {}

  // Until SIGINT/SIGTERM (looked for once per poll period), --exit-after or rig silence.
  int run(hil::rt::StopSignals& stop) {
    while (!stop.requested()) {
      const int64_t now_ns = hil::rt::monotonic_ns();
      if (exit_after_reached(now_ns)) {
        if (!opt_.quiet)
          std::fprintf(stderr, "hil-fw: --exit-after %.3f s reached, exiting\n", opt_.exit_after_s);
        return 0;
      }
      // Everything that arrived first, so each control period runs on the newest sensor frame
      // (docs/protocol.md, timing): after a stall (the process stopped, a slow host) the backlog
      // is read in one go and superseded frames are counted, not answered one by one.
      // A stall of several control periods (the process was stopped, the host starved it): the
      // estimator's differences would span the whole stall as if it were one period and kick the
      // plant; it restarts from the newest frame instead.
      if (!sensor_trigger_ && now_ns - next_tick_ns_ > kStallPeriods * period_ns_) {
        controller_.reset();
        ++stalls_;
      }
      drain_input();
      if (sensor_trigger_pending_) {
        sensor_trigger_pending_ = false;
        send_output();
      }
      if (now_ns >= next_tick_ns_) on_timer_tick(now_ns);
      if (now_ns >= next_heartbeat_ns_) send_heartbeat(now_ns);
      if (rig_never_spoke(now_ns)) {
        std::fprintf(stderr,
                     "hil-fw: no frame from the rig on %s within --start-timeout %.1f s, exiting\n",
                     std::string(link_.name()).c_str(), opt_.start_timeout_s);
        return hil::rt::kExitPeerMissing;
      }
      if (rig_silent(now_ns)) {
        if (!rig_lost_reported_)
          std::fprintf(stderr, "hil-fw: rig silent for %.1f s, exiting\n", opt_.rig_timeout_s);
        return hil::rt::kExitPeerMissing;
      }
      report_hang_up();
      wait_for_input();
    }
    return 0;
  }

  // Sensor frames that a newer one replaced before a control period used them.
  uint64_t superseded_sensor_frames() const noexcept { return superseded_; }
  uint64_t stalls() const noexcept { return stalls_; }
  // Seconds from start-up to the fall cut-off; negative when it did not trip.
  double tripped_after_s() const noexcept {
    return tripped_at_ns_ == 0 ? -1.0 : static_cast<double>(tripped_at_ns_ - start_ns_) / 1e9;
  }

  void on_frame(const hil::link::Frame& frame, int64_t) noexcept override {
    hil::link::visit_frame(frame, hil::link::Overloaded{
                                      [&](const hil::link::SensorFrame& s) { on_sensor(s); },
                                      [](const hil::link::ActuatorFrame&) {},
                                      [&](const hil::link::Heartbeat& hb) { on_heartbeat(hb); },
                                  });
    last_rig_frame_ns_ = hil::rt::monotonic_ns();
  }

 private:
  bool exit_after_reached(int64_t now_ns) const {
    return opt_.exit_after_s > 0 && first_output_ns_ != 0 &&
           now_ns - first_output_ns_ >= static_cast<int64_t>(opt_.exit_after_s * 1e9);
  }

  // Before the rig's first frame, --rig-timeout does not run: a DUT started before its rig (or on a
  // wrong device) would wait forever without a word.
  bool rig_never_spoke(int64_t now_ns) const {
    return last_rig_frame_ns_ == 0 && opt_.start_timeout_s > 0 &&
           now_ns - start_ns_ > static_cast<int64_t>(opt_.start_timeout_s * 1e9);
  }

  bool rig_silent(int64_t now_ns) const {
    return last_rig_frame_ns_ != 0 &&
           now_ns - last_rig_frame_ns_ > static_cast<int64_t>(opt_.rig_timeout_s * 1e9);
  }

  // Reads until nothing more is waiting (bounded: kMaxDrainReads receive calls of at most 4 KiB).
  void drain_input() {
    for (int i = 0; i < kMaxDrainReads; ++i) {
      if (link_.receive(*this) == 0) break;
    }
  }

  // The rig's heartbeat (docs/protocol.md, section 5.3): our own role means the link is looped
  // back; the rig's uptime going backwards means the rig restarted. Both are reported once per
  // occurrence on stderr; the controller carries on with the sensor frames it gets.
  void on_heartbeat(const hil::link::Heartbeat& hb) {
    if (hb.role == hil::link::Role::kDut) {
      if (!looped_back_reported_ && !opt_.quiet) {
        std::fprintf(stderr,
                     "hil-fw: a heartbeat with the DUT role: the link is looped back or wired "
                     "to another DUT\n");
      }
      looped_back_reported_ = true;
      return;
    }
    const auto back = static_cast<int32_t>(rig_uptime_ms_ - hb.uptime_ms);
    if (have_rig_uptime_ && back > kRigRestartToleranceMs) {
      ++rig_restarts_;
      if (!opt_.quiet) {
        std::fprintf(stderr, "hil-fw: the rig restarted (its uptime went from %.3f s to %.3f s)\n",
                     rig_uptime_ms_ / 1e3, hb.uptime_ms / 1e3);
      }
    }
    have_rig_uptime_ = true;
    rig_uptime_ms_ = hb.uptime_ms;
  }

  void on_timer_tick(int64_t now_ns) {
    if (!sensor_trigger_ && controller_.has_sensor()) send_output();
    // Keep the phase of the control timer, like a hardware timer interrupt would.
    do next_tick_ns_ += period_ns_;
    while (next_tick_ns_ <= now_ns);
  }

  // The controller keeps the newest codes; an output is computed only after the input is drained
  // (the timer tick, or the sensor trigger once per drain), so a frame that a newer one replaces
  // first is never answered.
  void on_sensor(const hil::link::SensorFrame& s) {
    if (unused_sensor_) ++superseded_;
    unused_sensor_ = true;
    controller_.on_sensor(s.seq, std::span<const int32_t>(s.counts.data(), s.channel_count));
    if (controller_.has_sensor() && sensor_trigger_ &&
        s.seq % opt_.sensor_frames_per_control == 0) {
      sensor_trigger_pending_ = true;
    }
  }

  void send_output() {
    ++periods_;
    // --skip-every N: the Nth, 2Nth, ... period computes nothing and sends nothing, as a
    // controller that misses its timer would (dut_seq does not advance: no frame is lost).
    if (opt_.skip_every > 0 && periods_ % opt_.skip_every == 0) return;
    hil::link::ActuatorFrame a;
    a.dut_seq = dut_seq_++;
    std::array<double, hil::link::kMaxChannels> duty{};
    const std::size_t n = controller_.compute(duty);
    // After compute(): the seq of the frame this duty acted on (read before, it named the
    // previous period's frame and the rig measured a period too much).
    a.sensor_seq = controller_.sensor_seq_used();
    unused_sensor_ = false;
    a.channel_count = static_cast<uint8_t>(n);
    const double mutation = opt_.defect == "sign" ? -1.0 : opt_.defect == "half_gain" ? 0.5 : 1.0;
    if (trip_limit_rad_ > 0 && tripped_at_ns_ == 0 &&
        std::abs(controller_.tilt_rad()) > trip_limit_rad_) {
      tripped_at_ns_ = hil::rt::monotonic_ns();
    }
    const double cut = tripped_at_ns_ != 0 ? 0.0 : 1.0;  // latched until restart
    for (std::size_t i = 0; i < n; ++i) {
      const double d = cut * mutation * duty[i];
      a.duty_q15[i] =
          opt_.defect == "no_saturation" ? q15_without_saturation(d) : hil::link::duty_to_q15(d);
    }
    // --inject-delay-us N: the answer leaves N us late (a slow control path). The timer keeps its
    // phase; a delay of a whole period or more also makes periods be skipped.
    if (opt_.inject_delay_us > 0) {
      hil::rt::sleep_until_ns(hil::rt::monotonic_ns() + int64_t{opt_.inject_delay_us} * 1000);
    }
    link_.send(a);
    if (first_output_ns_ == 0) first_output_ns_ = hil::rt::monotonic_ns();
  }

  void send_heartbeat(int64_t now_ns) {
    hil::link::Heartbeat hb;
    hb.role = hil::link::Role::kDut;
    hb.seq = hb_seq_++;
    hb.uptime_ms = static_cast<uint32_t>((now_ns - start_ns_) / 1'000'000);
    hb.plant_id = plant_id_;  // the rig refuses a DUT built for another plant
    hb.port_table_hash = port_table_hash_;
    link_.send(hb);
    next_heartbeat_ns_ += kHeartbeatPeriodNs;
  }

  void report_hang_up() {
    if (link_.state() == hil::link::LinkState::kDown && !rig_lost_reported_) {
      std::fprintf(stderr, "hil-fw: link %s hung up (rig gone?)\n",
                   std::string(link_.name()).c_str());
      rig_lost_reported_ = true;
    }
  }

  // Sleep until the next tick or until bytes arrive, whichever is first. A hung-up pty reports
  // POLLHUP at once, so while the link is down sleep a fixed 10 ms instead of spinning.
  void wait_for_input() {
    const int64_t wait_ns = std::min(next_tick_ns_, next_heartbeat_ns_) - hil::rt::monotonic_ns();
    if (link_.state() == hil::link::LinkState::kDown) {
      hil::rt::sleep_until_ns(hil::rt::monotonic_ns() + 10'000'000);
    } else if (wait_ns > 0) {
      pollfd pfd{open_.fd(), POLLIN, 0};
      const timespec timeout = hil::rt::to_timespec(wait_ns);
      ::ppoll(&pfd, 1, &timeout, nullptr);
    }
  }

  static constexpr int64_t kHeartbeatPeriodNs = 100'000'000;
  static constexpr int kMaxDrainReads = 16;  // 64 KiB: more than a pty holds
  // A stall: the timer is this many periods late (50 ms at 200 Hz, the rig's default DUT
  // timeout). Shorter delays (a loaded host) keep the estimator, as before.
  static constexpr int64_t kStallPeriods = 10;
  static constexpr int32_t kRigRestartToleranceMs = 250;
  const Options& opt_;
  hil::link::OpenLink& open_;
  hil::link::DutLink& link_;
  hil::fw::Controller& controller_;
  const hil::link::PlantId plant_id_;
  const uint32_t port_table_hash_;
  const bool sensor_trigger_;
  const double trip_limit_rad_;  // 0: no fall cut-off
  const int64_t period_ns_;
  const int64_t start_ns_;
  int64_t next_tick_ns_;
  int64_t next_heartbeat_ns_;
  int64_t last_rig_frame_ns_ = 0;
  int64_t first_output_ns_ = 0;  // the --exit-after clock starts with the first output
  uint32_t dut_seq_ = 0;
  uint32_t hb_seq_ = 0;
  uint64_t periods_ = 0;  // control periods so far (for --skip-every)
  bool rig_lost_reported_ = false;
  bool sensor_trigger_pending_ = false;
  bool unused_sensor_ = false;  // a sensor frame arrived that no output used yet
  uint64_t superseded_ = 0;
  bool looped_back_reported_ = false;
  bool have_rig_uptime_ = false;
  uint32_t rig_uptime_ms_ = 0;
  uint64_t rig_restarts_ = 0;
  uint64_t stalls_ = 0;        // controller restarts after a stall
  int64_t tripped_at_ns_ = 0;  // when the fall cut-off latched; 0: not tripped
};

int run(const Options& opt, hil::rt::StopSignals& stop) {
  if (opt.priority > 0) apply_rt_priority(opt.priority);
  // The preset first: a bad one is reported before the link is opened.
  const PlantController pc = make_plant_controller(opt);
  if (opt.trip_deg > 0 && std::isnan(pc.controller->tilt_rad())) {
    std::fprintf(stderr,
                 "hil-fw: --trip-deg: %.*s has no tilt estimate (it starts hanging): nothing to "
                 "cut off; allowed 0 with it\n",
                 static_cast<int>(pc.controller->name().size()), pc.controller->name().data());
    return hil::rt::kExitUsage;
  }
  hil::link::OpenLink open = hil::link::make_link(opt.link);
  FirmwareLoop loop(opt, open, pc);
  const int rc = loop.run(stop);
  // Superseded frames are the normal case (1 kHz sensor frames, 200 Hz control): said only with
  // the stalls that made a backlog worth mentioning.
  if (!opt.quiet && loop.tripped_after_s() >= 0) {
    std::fprintf(stderr, "hil-fw: fall cut-off (--trip-deg %.1f) tripped %.3f s after start\n",
                 opt.trip_deg, loop.tripped_after_s());
  }
  if (!opt.quiet && loop.stalls() > 0) {
    std::fprintf(stderr,
                 "hil-fw: controller restarts after a stall of its timer: %llu (sensor frames "
                 "superseded by a newer one before use: %llu)\n",
                 static_cast<unsigned long long>(loop.stalls()),
                 static_cast<unsigned long long>(loop.superseded_sensor_frames()));
  }
  return rc;
}

void add_options(CLI::App& app, Options& opt) {
  app.footer(hil::rt::exit_code_table());
  app.option_defaults()->always_capture_default();
  app.add_option("--plant", opt.plant, "plant whose reference controller runs (default rwp)")
      ->check(CLI::IsMember(hil::plant::plant_choices()));
  app.add_option("--controller", opt.controller, hil::plant::describe_controllers())
      ->check(CLI::IsMember(hil::plant::controller_choices()));
  app.add_option("--plant-config", opt.plant_config,
                 "plant TOML the controller is configured from (default "
                 "config/plants/<plant>.toml)");
  hil::link::add_link_options(app, opt.link,
                              {hil::link::LinkKind::kSerial, hil::link::LinkKind::kCan});
  app.add_option("--rate-hz", opt.rate_hz, "control rate in Hz (default: the controller's own)")
      ->check(hil::rt::finite_range(1.0, 10000.0));
  app.add_option(
         "--exit-after", opt.exit_after_s,
         "fault injection: exit this many seconds after the first control output (0 = never)")
      ->check(hil::rt::finite_range(0, 1e7, "seconds"));
  app.add_option("--inject-delay-us", opt.inject_delay_us,
                 "fault injection: send every actuator frame this many microseconds after "
                 "computing it (a DUT that answers late; 0 = off)")
      ->check(CLI::Range(0u, 1000000u));
  app.add_option("--defect", opt.defect,
                 "a deliberate defect, to check that a scenario suite catches it: sign (the duty's "
                 "sign flipped), half_gain (the duty halved), no_trip (no fall cut-off), "
                 "no_saturation (Q15 without a clamp: +1 wraps to -1); none = the reference "
                 "firmware")
      ->check(CLI::IsMember({"none", "sign", "half_gain", "no_trip", "no_saturation"}));
  app.add_option("--trip-deg", opt.trip_deg,
                 "fall cut-off: once |tilt| (the controller's estimate) exceeds this, every duty "
                 "is 0 until restart (0 = none; not with the swing-up controller)")
      ->check(hil::rt::finite_range(0, 180.0, "deg"));
  app.add_option("--skip-every", opt.skip_every,
                 "fault injection: every Nth control period sends no actuator frame (a DUT that "
                 "skips periods; 0 = off, N >= 2)")
      ->check(CLI::Range(0u, 1000000u));
  app.add_option("--rig-timeout", opt.rig_timeout_s,
                 "exit when no frame from the rig for this long, s")
      ->check(hil::rt::finite_range(0.01, 3600.0, "seconds"));
  app.add_option("--start-timeout", opt.start_timeout_s,
                 "exit 5 when no frame from the rig arrived this long after start, s (0: wait "
                 "forever)")
      ->check(hil::rt::finite_range(0, 86400.0, "seconds"));
  app.add_option("--trigger", opt.trigger,
                 "what starts a control period: timer (own clock at the control rate) or sensor "
                 "(every Nth sensor frame)")
      ->check(CLI::IsMember({"timer", "sensor"}));
  app.add_option("--sensor-frames-per-control", opt.sensor_frames_per_control,
                 "with --trigger sensor: run on every Nth sensor frame")
      ->check(CLI::Range(1u, 1000u));
  // The old name (it meant something else in hil-rig): kept for one release.
  app.add_option_function<uint32_t>("--sensor-divider",
                                    [&opt](uint32_t n) {
                                      std::fprintf(stderr,
                                                   "hil-fw: --sensor-divider is deprecated; use "
                                                   "--sensor-frames-per-control\n");
                                      opt.sensor_frames_per_control = n;
                                    })
      ->group("")
      ->check(CLI::Range(1u, 1000u));
  app.add_option("--priority", opt.priority, "SCHED_FIFO priority (0 = stay SCHED_OTHER)")
      ->check(CLI::Range(0, 99));
  app.add_flag("--quiet", opt.quiet, "no informational messages");
}

// What CLI11 cannot check alone; prints why and returns false.
bool options_valid(const Options& opt) {
  if (opt.skip_every == 1) {
    std::fprintf(stderr,
                 "hil-fw: --skip-every 1 would skip every period; allowed 0 (off) or >= 2\n");
    return false;
  }
  if (opt.link.kind == hil::link::LinkKind::kSerial && opt.link.device.empty()) {
    std::fprintf(stderr, "hil-fw: --link serial needs --device PATH\n");
    return false;
  }
  try {  // a controller another plant has ("--plant rwp --controller paper")
    (void)hil::plant::find_controller(hil::plant::find_plant(opt.plant), opt.controller);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hil-fw: %s\n", e.what());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-fw: reference DUT firmware (the plant's reference controller), host build"};
  // parse() of a vector does not take the program name from argv[0]: --help's "Usage: hil-fw".
  app.name("hil-fw");
  Options opt;
  add_options(app, opt);
  std::vector<std::string> args = rewrite_deprecated_link(argc, argv);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last to first
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? hil::rt::kExitOk : hil::rt::kExitUsage;
  }
  if (!options_valid(opt)) return hil::rt::kExitUsage;
  hil::rt::StopSignals stop;
  try {
    return run(opt, stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-fw: %s\n", e.what());
    return hil::rt::exit_code_for(e);  // a bad preset: nothing was run
  }
}
