#include "systick.hpp"

#include "cortex_m.hpp"

namespace hil::mcu::board {
namespace {
volatile uint32_t g_ticks = 0;
uint32_t g_period_cycles = 1;
constexpr uint32_t kEnable = 1u << 0, kTickInt = 1u << 1, kProcessorClock = 1u << 2;
}  // namespace

void start_systick(uint32_t period_cycles) noexcept {
  g_period_cycles = period_cycles;
  reg(kSysTickLoad) = period_cycles - 1;
  reg(kSysTickVal) = 0;
  reg(kSysTickCtrl) = kEnable | kTickInt | kProcessorClock;
}

uint32_t systick_ticks() noexcept {
  return g_ticks;
}

SysTickTime systick_now() noexcept {
  constexpr uintptr_t kIcsr = 0xE000ED04;
  constexpr uint32_t kPendSysTick = 1u << 26;
  SysTickTime t;
  uint32_t ticks = 0;
  do {
    ticks = g_ticks;
    t.ticks = ticks;
    uint32_t val = reg(kSysTickVal) & 0x00FFFFFFu;
    // The counter wrapped but its interrupt is not taken yet: count that period, and read the
    // counter again (the first read may be from before the wrap).
    if (reg(kIcsr) & kPendSysTick) {
      ++t.ticks;
      val = reg(kSysTickVal) & 0x00FFFFFFu;
    }
    t.cycles = g_period_cycles - 1 - val;  // it counts down
  } while (ticks != g_ticks);
  return t;
}

uint32_t cycles_since(SysTickTime start) noexcept {
  const SysTickTime now = systick_now();
  const uint32_t cycles = (now.ticks - start.ticks) * g_period_cycles + now.cycles - start.cycles;
  // Under qemu the counter can wrap before the pending bit shows (the emulator raises the
  // interrupt later): an interval that came out negative is one period short.
  return static_cast<int32_t>(cycles) < 0 ? cycles + g_period_cycles : cycles;
}

}  // namespace hil::mcu::board

// The vector table's SysTick entry (startup.cpp).
extern "C" void systick_handler() {
  hil::mcu::board::g_ticks = hil::mcu::board::g_ticks + 1;
}
