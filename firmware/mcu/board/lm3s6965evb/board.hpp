#pragma once
// The Stellaris LM3S6965 evaluation board (Cortex-M3, 50 MHz) as qemu-system-arm emulates it
// (-M lm3s6965evb). Its PL011 UARTs have 16-byte FIFOs, which qemu's model fills without waiting
// for the firmware, so the emulated link carries the rig's 1 kHz sensor stream (docs/firmware.md
// "Boards"). Porting to another board replaces this folder.
#include <cstdint>

#include "buffered_uart.hpp"
#include "cortex_m.hpp"
#include "pl011_uart.hpp"

namespace hil::mcu::board {

inline constexpr const char* kBoardName = "lm3s6965evb";
inline constexpr const char* kQemuMachine = "lm3s6965evb";
inline constexpr uint32_t kCpuClockHz = 50'000'000;

// The PLL from the 8 MHz crystal, 200 MHz / 4 = 50 MHz (LM3S6965 data sheet, "Initialization and
// Configuration" of the clock): bypass, power the PLL up, wait for its lock, divide, switch over.
// Also the clock gates of UART0 and UART1 (and of the GPIO ports A and D their pins are on).
inline void start_clock() noexcept {
  constexpr uintptr_t kRis = 0x400FE050, kRcc = 0x400FE060, kRcgc1 = 0x400FE104,
                      kRcgc2 = 0x400FE108;
  constexpr uint32_t kBypass = 1u << 11, kPowerDown = 1u << 13, kUseSysDiv = 1u << 22,
                     kXtalMask = 0xFu << 6, kXtal8MHz = 0xEu << 6, kOscSrcMask = 3u << 4,
                     kSysDivMask = 0xFu << 23, kSysDiv4 = 3u << 23, kPllLocked = 1u << 6;
  uint32_t rcc = (reg(kRcc) | kBypass) & ~kUseSysDiv;
  reg(kRcc) = rcc;
  rcc = (rcc & ~(kXtalMask | kOscSrcMask | kPowerDown)) | kXtal8MHz;
  reg(kRcc) = rcc;
  for (int i = 0; i < 100000 && !(reg(kRis) & kPllLocked); ++i) {
  }
  rcc = (rcc & ~kSysDivMask) | kSysDiv4 | kUseSysDiv;
  reg(kRcc) = rcc;
  reg(kRcc) = rcc & ~kBypass;
  reg(kRcgc1) = reg(kRcgc1) | 0x3u;         // UART0, UART1
  reg(kRcgc2) = reg(kRcgc2) | 0x1u | 0x8u;  // GPIOA (U0Rx/U0Tx PA0/PA1), GPIOD (U1Rx/U1Tx PD2/PD3)
}

using Uart = BufferedUart<Pl011UartRegisters>;
// UART0 carries the rig's protocol link (interrupt 5), UART1 the console (interrupt 6).
inline constexpr UartPort kLinkUart{0x4000C000, 5};
inline constexpr UartPort kConsoleUart{0x4000D000, 6};
inline constexpr int kIrqCount = 48;

}  // namespace hil::mcu::board
