#pragma once
// SysTick as the control timer: one interrupt per control period from the CPU clock, a tick
// counter the main loop reads, and the counter value for timing a task within a period.
#include <cstdint>

namespace hil::mcu::board {

// A point in time: control periods since start, and CPU cycles into the present one.
struct SysTickTime {
  uint32_t ticks = 0;
  uint32_t cycles = 0;
};

// Starts SysTick with one interrupt every `period_cycles` CPU cycles (at most 2^24).
void start_systick(uint32_t period_cycles) noexcept;
// Control periods since start_systick (written by the SysTick handler only).
uint32_t systick_ticks() noexcept;
// Now, read so that a period boundary between the two reads is seen (interrupts enabled).
SysTickTime systick_now() noexcept;
// CPU cycles from `start` to now.
uint32_t cycles_since(SysTickTime start) noexcept;

}  // namespace hil::mcu::board
