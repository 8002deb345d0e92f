#pragma once
// The registers of the Arm PrimeCell PL011 UART as the Stellaris LM3S6965 has it (its data sheet,
// "UART"): 16-byte RX and TX FIFOs and one combined interrupt. For BufferedUart.
#include <cstdint>

#include "cortex_m.hpp"

namespace hil::mcu::board {

class Pl011UartRegisters {
 public:
  void start(uintptr_t base, uint32_t clock_hz, uint32_t baud) noexcept {
    base_ = base;
    r(kCtl) = 0;
    // Divisor = clock / (16 baud) as 16.6 fixed point: 50 MHz / (16 x 921600) = 3.39.
    const uint32_t div64 = (clock_hz * 4u + baud / 2) / baud;  // 64 x clock / (16 baud)
    r(kIbrd) = div64 / 64;
    r(kFbrd) = div64 % 64;
    r(kLcrh) = kLcrhWlen8 | kLcrhFifoEnable;
    r(kImsc) = kIntRx | kIntRxTimeout | kIntTx;
    r(kCtl) = kCtlEnable | kCtlTxEnable | kCtlRxEnable;
  }
  void clear_interrupts() noexcept { r(kIcr) = kIntRx | kIntRxTimeout | kIntTx; }
  bool take_rx_overrun() noexcept {
    if (!(r(kRsr) & kRsrOverrun)) return false;
    r(kRsr) = 0;  // any write clears the error flags
    return true;
  }
  bool rx_ready() noexcept { return (r(kFr) & kFrRxEmpty) == 0; }
  uint8_t rx_read() noexcept { return static_cast<uint8_t>(r(kDr) & 0xFF); }
  bool tx_free() noexcept { return (r(kFr) & kFrTxFull) == 0; }
  void tx_write(uint8_t byte) noexcept { r(kDr) = byte; }

 private:
  static constexpr uintptr_t kDr = 0x000, kRsr = 0x004, kFr = 0x018, kIbrd = 0x024, kFbrd = 0x028,
                             kLcrh = 0x02C, kCtl = 0x030, kImsc = 0x038, kIcr = 0x044;
  static constexpr uint32_t kRsrOverrun = 1u << 3;
  static constexpr uint32_t kFrRxEmpty = 1u << 4, kFrTxFull = 1u << 5;
  static constexpr uint32_t kLcrhFifoEnable = 1u << 4, kLcrhWlen8 = 3u << 5;
  static constexpr uint32_t kCtlEnable = 1u << 0, kCtlTxEnable = 1u << 8, kCtlRxEnable = 1u << 9;
  static constexpr uint32_t kIntRx = 1u << 4, kIntTx = 1u << 5, kIntRxTimeout = 1u << 6;
  volatile uint32_t& r(uintptr_t offset) noexcept { return reg(base_ + offset); }
  uintptr_t base_ = 0;
};

}  // namespace hil::mcu::board
