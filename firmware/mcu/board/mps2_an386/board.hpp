#pragma once
// The MPS2 AN386 FPGA image (Cortex-M4F) as qemu-system-arm emulates it (-M mps2-an386).
// Porting to another board replaces this folder: board.hpp, its UART registers and memory.ld.in
// (docs/firmware.md "Porting the HAL").
#include <cstdint>

#include "buffered_uart.hpp"
#include "cmsdk_uart.hpp"
#include "cortex_m.hpp"

namespace hil::mcu::board {

inline constexpr const char* kBoardName = "mps2-an386";
inline constexpr const char* kQemuMachine = "mps2-an386";
// SYSCLK of the AN386 image: fixed at 25 MHz (no PLL to set up); SysTick counts it.
inline constexpr uint32_t kCpuClockHz = 25'000'000;
inline void start_clock() noexcept {}

using Uart = BufferedUart<CmsdkUartRegisters>;
// UART0 carries the rig's protocol link (interrupts 0 RX, 1 TX), UART1 the console (2, 3).
inline constexpr UartPort kLinkUart{0x40004000, 0, 1};
inline constexpr UartPort kConsoleUart{0x40005000, 2, 3};
inline constexpr int kIrqCount = 32;

}  // namespace hil::mcu::board
