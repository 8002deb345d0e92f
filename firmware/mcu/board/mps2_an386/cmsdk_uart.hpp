#pragma once
// The registers of the Arm CMSDK APB UART (CoreLink SDK-101 Technical Reference Manual): one-byte
// RX and TX holding registers, an RX and a TX interrupt. For BufferedUart.
#include <cstdint>

#include "cortex_m.hpp"

namespace hil::mcu::board {

class CmsdkUartRegisters {
 public:
  void start(uintptr_t base, uint32_t clock_hz, uint32_t baud) noexcept {
    base_ = base;
    r(kBaudDiv) = clock_hz / baud;  // at least 16: 25 MHz / 921600 = 27
    r(kCtrl) = kCtrlTxEn | kCtrlRxEn | kCtrlTxInt | kCtrlRxInt;
  }
  void clear_interrupts() noexcept { r(kIntStatus) = kIntTx | kIntRx; }  // write-one-to-clear
  bool take_rx_overrun() noexcept {
    if (!(r(kState) & kStateRxOverrun)) return false;
    r(kState) = kStateRxOverrun;
    return true;
  }
  bool rx_ready() noexcept { return (r(kState) & kStateRxFull) != 0; }
  uint8_t rx_read() noexcept { return static_cast<uint8_t>(r(kData)); }
  bool tx_free() noexcept { return (r(kState) & kStateTxFull) == 0; }
  void tx_write(uint8_t byte) noexcept { r(kData) = byte; }

 private:
  static constexpr uintptr_t kData = 0x00, kState = 0x04, kCtrl = 0x08, kIntStatus = 0x0C,
                             kBaudDiv = 0x10;
  static constexpr uint32_t kStateTxFull = 1u << 0, kStateRxFull = 1u << 1,
                            kStateRxOverrun = 1u << 3;
  static constexpr uint32_t kCtrlTxEn = 1u << 0, kCtrlRxEn = 1u << 1, kCtrlTxInt = 1u << 2,
                            kCtrlRxInt = 1u << 3;
  static constexpr uint32_t kIntTx = 1u << 0, kIntRx = 1u << 1;
  volatile uint32_t& r(uintptr_t offset) noexcept { return reg(base_ + offset); }
  uintptr_t base_ = 0;
};

}  // namespace hil::mcu::board
