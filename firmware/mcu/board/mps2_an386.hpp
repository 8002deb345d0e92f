#pragma once
// The MPS2 AN386 FPGA image (Cortex-M4F) as qemu-system-arm emulates it: the addresses and
// interrupt numbers the firmware uses. Porting to another board replaces this file, the UART
// driver and the linker script (docs/firmware.md "Porting the HAL").
#include <cstdint>

namespace hil::mcu::board {

// SYSCLK of the AN386 image: fixed at 25 MHz (no PLL to set up); SysTick counts it.
inline constexpr uint32_t kCpuClockHz = 25'000'000;
// CMSDK APB UARTs (base address, RX and TX interrupt numbers): UART0 carries the rig's protocol
// link, UART1 the text console. startup.cpp's vector table routes interrupts 0-3 to them.
struct UartPort {
  uintptr_t base;
  int rx_irq, tx_irq;
};
inline constexpr UartPort kUart0{0x40004000, 0, 1};
inline constexpr UartPort kUart1{0x40005000, 2, 3};
inline constexpr int kIrqCount = 32;

// Cortex-M system registers (ARMv7-M Architecture Reference Manual, B3).
inline volatile uint32_t& reg(uintptr_t address) noexcept {
  return *reinterpret_cast<volatile uint32_t*>(address);  // NOLINT(performance-no-int-to-ptr)
}
inline constexpr uintptr_t kSysTickCtrl = 0xE000E010;
inline constexpr uintptr_t kSysTickLoad = 0xE000E014;
inline constexpr uintptr_t kSysTickVal = 0xE000E018;
inline constexpr uintptr_t kNvicIser0 = 0xE000E100;
inline constexpr uintptr_t kNvicIpr0 = 0xE000E400;  // 8-bit priority fields, one per IRQ
inline constexpr uintptr_t kScbCpacr = 0xE000ED88;

inline void enable_irq(int irq, uint8_t priority) noexcept {
  reinterpret_cast<volatile uint8_t*>(kNvicIpr0)[irq] = priority;  // NOLINT
  reg(kNvicIser0 + 4 * (irq / 32)) = 1u << (irq % 32);
}

inline void disable_interrupts() noexcept { asm volatile("cpsid i" ::: "memory"); }
inline void enable_interrupts() noexcept { asm volatile("cpsie i" ::: "memory"); }
// Sleeps until an interrupt is pending; called with interrupts disabled, so that one arriving
// between the caller's last check and the sleep still wakes it (WFI wakes on a pending interrupt
// even while PRIMASK masks it; it is taken at enable_interrupts()).
inline void wait_for_interrupt() noexcept { asm volatile("dsb\n wfi" ::: "memory"); }

}  // namespace hil::mcu::board
