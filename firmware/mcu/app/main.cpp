// The firmware of the Cortex-M image: the plant's reference controller (firmware/core) and the
// DUT side of protocol v2 (FirmwareApp) on the board's link UART (board.hpp), a text console on
// a second UART, and SysTick as the control timer. Which controller, and its configuration from the
// plant's preset, come from the generated hil_mcu_image_config.hpp (hil-mcu-config, at build
// time). No heap, no exceptions, no RTTI; every object is static.
#include <array>
#include <cmath>
#include <cstdint>

#include "board.hpp"
#include "console_line.hpp"
#include "hil/fw/firmware_app.hpp"
#include "hil_mcu_image_config.hpp"
#include "semihosting.hpp"
#include "systick.hpp"

extern "C" uint32_t __stack_bottom, __stack_top;
extern "C" const uint32_t hil_stack_paint;

namespace {
namespace board = hil::mcu::board;
namespace image = hil::mcu::image;

constexpr uint32_t kLinkBaud = 921600;  // the rig's default (--baud)
constexpr uint32_t kConsoleBaud = 115200;
constexpr uint32_t kStatusPeriodMs = 1000;
// The qemu image ends (semihosting, exit 5 as hil-fw's --start-timeout) when no rig spoke this
// long after boot, or when the rig has been gone this long: an emulated board left behind by a
// rig that died would otherwise run forever. A board keeps waiting.
constexpr uint32_t kStartTimeoutMs = 30'000;
constexpr uint32_t kRigGoneExitMs = 60'000;
constexpr uint32_t kExitPeerMissing = 5;  // hil/rt/exit_codes.hpp

board::Uart g_link;
board::Uart g_console;
image::Controller g_controller(image::kControllerConfig);

class LinkSink final : public hil::fw::ByteSink {
 public:
  bool write(std::span<const uint8_t> bytes) noexcept override { return g_link.write(bytes); }
};

// Cycles of the calls that produced an actuator frame (decode, control law, encode, queueing;
// with the interrupts that preempted them), and the control periods the main loop missed.
struct ControlTiming {
  uint32_t last = 0, max = 0, count = 0;
  uint64_t sum = 0;
  uint32_t missed_ticks = 0;
  void add(uint32_t cycles) noexcept {
    last = cycles;
    max = cycles > max ? cycles : max;
    sum += cycles;
    ++count;
  }
};

// Bytes of stack ever used: from the top down to the lowest word that lost its paint.
uint32_t stack_used_bytes() noexcept {
  const uint32_t* p = &__stack_bottom;
  while (p < &__stack_top && *p == hil_stack_paint) ++p;
  return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&__stack_top) -
                               reinterpret_cast<uintptr_t>(p));
}

void print_boot_line(uint32_t period_us) {
  hil::mcu::ConsoleLine line;
  line.text("hil-mcu: boot")
      .field("image", image::kImageName)
      .field("board", board::kBoardName)
      .field("controller", g_controller.name())
      .field("plant_id", static_cast<uint32_t>(image::kPlantId))
      .field_hex("port_table_hash", image::kPortTableHash)
      .field("control_period_us", period_us)
      .field("trigger", image::kSensorTrigger ? "sensor" : "timer")
      .field("cpu_clock_hz", board::kCpuClockHz)
      .field("link_baud", kLinkBaud);
  (void)g_console.write(line.finish());
}

void print_status(const char* what, uint32_t now_ms, const hil::fw::FirmwareApp& app,
                  const ControlTiming& t) {
  const auto& d = app.decode_stats();
  const auto& c = app.counters();
  hil::mcu::ConsoleLine line;
  line.text("hil-mcu: ")
      .text(what)
      .field("uptime_ms", now_ms)
      .field("frames_ok", d.frames_ok)
      .field("crc_errors", d.crc_errors)
      .field("cobs_errors", d.cobs_errors)
      .field("length_errors", d.length_errors)
      .field("unknown_type", d.unknown_type)
      .field("version_errors", d.version_errors)
      .field("value_errors", d.value_errors)
      .field("oversize", d.oversize)
      .field("rx_ring_drops", g_link.rx_ring_drops())
      .field("rx_overruns", g_link.rx_overruns())
      .field("actuator_frames", c.actuator_frames)
      .field("heartbeats", c.heartbeats)
      .field("tx_frames_dropped", g_link.tx_frames_dropped())
      .field("superseded", c.superseded)
      .field("stale_sensor", c.stale_sensor)
      .field("rig_lost", c.rig_lost)
      .field("rig_back", c.rig_back)
      .field("rig_restarts", c.rig_restarts)
      .field("looped_back", c.looped_back)
      .field("control_cycles_last", t.last)
      .field("control_cycles_max", t.max)
      .field("control_cycles_mean", t.count ? t.sum / t.count : 0)
      .field("missed_ticks", t.missed_ticks)
      .field("stack_used_bytes", stack_used_bytes());
  (void)g_console.write(line.finish());
}

// The last console line out before the emulation ends (bounded: the ring drains in a few ms).
[[noreturn]] void exit_emulation(uint32_t code) {
  for (uint32_t i = 0; i < 10'000'000 && !g_console.tx_empty(); ++i) {
  }
  board::semihosting_exit(code);
}

// One call into the app, timed when it produced an actuator frame.
template <class Call>
void timed(const hil::fw::FirmwareApp& app, ControlTiming& timing, Call&& call) {
  const uint32_t frames = app.counters().actuator_frames;
  const board::SysTickTime start = board::systick_now();
  call();
  if (app.counters().actuator_frames != frames) timing.add(board::cycles_since(start));
}

}  // namespace

extern "C" void link_uart_handler() {
  g_link.on_interrupt();
}
extern "C" void console_uart_handler() {
  g_console.on_interrupt();
}

extern "C" int firmware_main() {
  board::start_clock();
  g_console.start(board::kConsoleUart, board::kCpuClockHz, kConsoleBaud);
  g_link.start(board::kLinkUart, board::kCpuClockHz, kLinkBaud);
  const double period_s = g_controller.control_period_s();
  const auto period_ms = static_cast<uint32_t>(std::lround(period_s * 1e3));
  print_boot_line(static_cast<uint32_t>(std::lround(period_s * 1e6)));

  LinkSink sink;
  hil::fw::FirmwareAppConfig cfg;
  cfg.plant_id = image::kPlantId;
  cfg.port_table_hash = image::kPortTableHash;
  cfg.sensor_trigger = image::kSensorTrigger;
  hil::fw::FirmwareApp app(g_controller, cfg, sink);
  ControlTiming timing;
  board::start_systick(static_cast<uint32_t>(std::lround(period_s * board::kCpuClockHz)));

  uint32_t seen_ticks = 0;
  uint32_t next_status_ms = kStatusPeriodMs;
  uint32_t rig_events = 0;
  uint32_t rig_lost_ms = 0;
  for (;;) {
    const uint32_t ticks = board::systick_ticks();
    const uint32_t now_ms = ticks * period_ms;
    std::array<uint8_t, 64> rx{};
    // Bounded: the ring holds at most kRingSize bytes more than were there at the start.
    for (std::size_t i = 0; i < 2 * board::Uart::kRingSize / rx.size(); ++i) {
      const std::size_t n = g_link.read(rx);
      if (n == 0) break;
      timed(app, timing, [&] { app.on_bytes(std::span<const uint8_t>(rx.data(), n), now_ms); });
    }
    if (ticks != seen_ticks) {
      timing.missed_ticks += ticks - seen_ticks - 1;
      seen_ticks = ticks;
      timed(app, timing, [&] { app.on_control_tick(now_ms); });
    }
    app.poll(now_ms);
    if (app.counters().rig_lost + app.counters().rig_back != rig_events) {
      rig_events = app.counters().rig_lost + app.counters().rig_back;
      if (!app.rig_present()) rig_lost_ms = now_ms;
      print_status(app.rig_present() ? "rig_back" : "rig_lost", now_ms, app, timing);
    }
    if (!app.heard_rig() && now_ms > kStartTimeoutMs) {
      print_status("no_rig_within_start_timeout_exiting", now_ms, app, timing);
      exit_emulation(kExitPeerMissing);
    }
    if (!app.rig_present() && app.counters().rig_lost > 0 &&
        now_ms - rig_lost_ms > kRigGoneExitMs) {
      print_status("rig_gone_exiting", now_ms, app, timing);
      exit_emulation(kExitPeerMissing);
    }
    if (static_cast<int32_t>(now_ms - next_status_ms) >= 0) {
      print_status("status", now_ms, app, timing);
      next_status_ms += kStatusPeriodMs;
    }
    board::disable_interrupts();
    if (!g_link.rx_pending() && board::systick_ticks() == seen_ticks) board::wait_for_interrupt();
    board::enable_interrupts();
  }
}
