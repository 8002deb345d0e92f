#include "cmsdk_uart.hpp"

#include "mps2_an386.hpp"

namespace hil::mcu::board {
namespace {
// Register offsets and bits (Arm CoreLink SDK-101 Technical Reference Manual, APB UART).
constexpr uintptr_t kData = 0x00, kState = 0x04, kCtrl = 0x08, kIntStatus = 0x0C, kBaudDiv = 0x10;
constexpr uint32_t kStateTxFull = 1u << 0, kStateRxFull = 1u << 1, kStateRxOverrun = 1u << 3;
constexpr uint32_t kCtrlTxEn = 1u << 0, kCtrlRxEn = 1u << 1, kCtrlTxInt = 1u << 2,
                   kCtrlRxInt = 1u << 3;
constexpr uint32_t kIntTx = 1u << 0, kIntRx = 1u << 1;
// Below the UARTs' own interrupt priority nothing runs but the main loop; SysTick is above.
constexpr uint8_t kUartIrqPriority = 0x80;
}  // namespace

void CmsdkUart::start(const UartPort& port, uint32_t clock_hz, uint32_t baud) noexcept {
  base_ = port.base;
  reg(base_ + kBaudDiv) = clock_hz / baud;  // at least 16: 25 MHz / 921600 = 27
  reg(base_ + kCtrl) = kCtrlTxEn | kCtrlRxEn | kCtrlTxInt | kCtrlRxInt;
  enable_irq(port.rx_irq, kUartIrqPriority);
  enable_irq(port.tx_irq, kUartIrqPriority);
}

void CmsdkUart::on_rx_interrupt() noexcept {
  reg(base_ + kIntStatus) = kIntRx;  // write-one-to-clear
  if (reg(base_ + kState) & kStateRxOverrun) {
    reg(base_ + kState) = kStateRxOverrun;
    rx_overruns_ = rx_overruns_ + 1;
  }
  while (reg(base_ + kState) & kStateRxFull) {
    (void)rx_.try_push(static_cast<uint8_t>(reg(base_ + kData)));  // a full ring counts a drop
  }
}

void CmsdkUart::on_tx_interrupt() noexcept {
  reg(base_ + kIntStatus) = kIntTx;
  kick_transmitter();
}

// Moves the next byte into the holding register if it is free. Called from the TX handler, and
// from write() with the TX interrupt masked: the transmitter is idle (no interrupt will come)
// when write() queues the first byte after a pause.
void CmsdkUart::kick_transmitter() noexcept {
  uint8_t byte = 0;
  if (!(reg(base_ + kState) & kStateTxFull) && tx_.try_pop(byte)) reg(base_ + kData) = byte;
}

std::size_t CmsdkUart::read(std::span<uint8_t> out) noexcept {
  std::size_t n = 0;
  while (n < out.size() && rx_.try_pop(out[n])) ++n;
  return n;
}

bool CmsdkUart::write(std::span<const uint8_t> bytes) noexcept {
  if (tx_.capacity() - tx_.size() < bytes.size()) {
    ++tx_dropped_;
    return false;
  }
  for (const uint8_t b : bytes) (void)tx_.try_push(b);
  disable_interrupts();
  kick_transmitter();
  enable_interrupts();
  return true;
}

}  // namespace hil::mcu::board
