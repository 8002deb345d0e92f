#pragma once
// Arm semihosting's SYS_EXIT_EXTENDED: ends the emulation with an exit code. Only for the qemu
// image (started with -semihosting-config enable=on, as hil-mcu does): on a board without a
// debugger attached the BKPT instruction is a HardFault. A real board never exits; it keeps
// waiting for its rig.
#include <cstdint>

namespace hil::mcu::board {

[[noreturn]] inline void semihosting_exit(uint32_t code) noexcept {
  // {ADP_Stopped_ApplicationExit, exit code}; r0 = SYS_EXIT_EXTENDED (0x20), r1 = its address.
  const uint32_t block[2] = {0x20026, code};
  register uint32_t r0 asm("r0") = 0x20;
  register const uint32_t* r1 asm("r1") = block;
  asm volatile("bkpt 0xab" : : "r"(r0), "r"(r1) : "memory");
  for (;;) {
  }
}

}  // namespace hil::mcu::board
