#pragma once
// Cortex-M system registers every board has (ARMv7-M Architecture Reference Manual, B3): SysTick,
// the NVIC, CPACR; and the interrupt mask and sleep instructions.
#include <cstdint>

namespace hil::mcu::board {

inline volatile uint32_t& reg(uintptr_t address) noexcept {
  return *reinterpret_cast<volatile uint32_t*>(address);  // NOLINT(performance-no-int-to-ptr)
}
inline constexpr uintptr_t kSysTickCtrl = 0xE000E010;
inline constexpr uintptr_t kSysTickLoad = 0xE000E014;
inline constexpr uintptr_t kSysTickVal = 0xE000E018;
inline constexpr uintptr_t kNvicIser0 = 0xE000E100;
inline constexpr uintptr_t kNvicIpr0 = 0xE000E400;  // 8-bit priority fields, one per IRQ
inline constexpr uintptr_t kScbCpacr = 0xE000ED88;

// A UART: its registers and the one NVIC line the firmware takes its interrupts on (a board whose
// UART has separate RX and TX lines routes both to the same handler).
struct UartPort {
  uintptr_t base;
  int irq;
  int second_irq = -1;  // the TX line of a UART with two; -1: none
};

inline void enable_irq(int irq, uint8_t priority) noexcept {
  reinterpret_cast<volatile uint8_t*>(kNvicIpr0)[irq] = priority;  // NOLINT
  reg(kNvicIser0 + 4 * (irq / 32)) = 1u << (irq % 32);
}

inline void disable_interrupts() noexcept {
  asm volatile("cpsid i" ::: "memory");
}
inline void enable_interrupts() noexcept {
  asm volatile("cpsie i" ::: "memory");
}
// Sleeps until an interrupt is pending; called with interrupts disabled, so that one arriving
// between the caller's last check and the sleep still wakes it (WFI wakes on a pending interrupt
// even while PRIMASK masks it; it is taken at enable_interrupts()).
inline void wait_for_interrupt() noexcept {
  asm volatile("dsb\n wfi" ::: "memory");
}

}  // namespace hil::mcu::board
