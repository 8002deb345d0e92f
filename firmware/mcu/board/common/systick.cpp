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

uint32_t systick_ticks() noexcept { return g_ticks; }

SysTickTime systick_now() noexcept {
  SysTickTime t;
  do {
    t.ticks = g_ticks;
    t.cycles = g_period_cycles - 1 - (reg(kSysTickVal) & 0x00FFFFFFu);  // it counts down
  } while (t.ticks != g_ticks);
  return t;
}

uint32_t cycles_since(SysTickTime start) noexcept {
  const SysTickTime now = systick_now();
  return (now.ticks - start.ticks) * g_period_cycles + now.cycles - start.cycles;
}

}  // namespace hil::mcu::board

// The vector table's SysTick entry (startup.cpp).
extern "C" void systick_handler() { hil::mcu::board::g_ticks = hil::mcu::board::g_ticks + 1; }
