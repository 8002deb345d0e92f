#pragma once
// An interrupt-driven UART for any register model (Registers: cmsdk_uart.hpp, pl011_uart.hpp):
// bytes move between the hardware and two rings in the interrupt handler, and the main loop only
// touches the rings. Each ring has one producer and one consumer (the handler and the main loop),
// so they need no lock.
#include <cstddef>
#include <cstdint>
#include <span>

#include "cortex_m.hpp"
#include "hil/rt/spsc_queue.hpp"

namespace hil::mcu::board {

template <class Registers>
class BufferedUart {
 public:
  // 11 ms of a 921600 baud line either way; a console status line (< 640 bytes) fits whole.
  static constexpr std::size_t kRingSize = 1024;

  // 8N1 at `baud` from the `clock_hz` peripheral clock, interrupts on. Not a constructor: a
  // static object with a constexpr constructor would be initialised data, and its rings would
  // take their size twice (flash and RAM) instead of once in .bss.
  void start(const UartPort& port, uint32_t clock_hz, uint32_t baud) noexcept {
    hw_.start(port.base, clock_hz, baud);
    enable_irq(port.irq, kUartIrqPriority);
    if (port.second_irq >= 0) enable_irq(port.second_irq, kUartIrqPriority);
  }

  // The UART's interrupt handler: everything received into the RX ring, the next bytes to send
  // out of the TX ring.
  void on_interrupt() noexcept {
    hw_.clear_interrupts();
    if (hw_.take_rx_overrun()) rx_overruns_ = rx_overruns_ + 1;
    while (hw_.rx_ready()) (void)rx_.try_push(hw_.rx_read());  // a full ring counts a drop
    kick_transmitter();
  }

  // Main loop: takes up to out.size() received bytes; returns how many.
  std::size_t read(std::span<uint8_t> out) noexcept {
    std::size_t n = 0;
    while (n < out.size() && rx_.try_pop(out[n])) ++n;
    return n;
  }
  // Main loop: queues all of `bytes`, or none when the TX ring has no room for all (a frame is
  // never sent in part); false and counted then.
  bool write(std::span<const uint8_t> bytes) noexcept {
    if (tx_.capacity() - tx_.size() < bytes.size()) {
      ++tx_dropped_;
      return false;
    }
    for (const uint8_t b : bytes) (void)tx_.try_push(b);
    // The transmitter is idle (no interrupt will come) when the first byte after a pause is
    // queued: start it, with the handler masked.
    disable_interrupts();
    kick_transmitter();
    enable_interrupts();
    return true;
  }
  bool rx_pending() const noexcept { return rx_.size() > 0; }
  bool tx_empty() const noexcept { return tx_.size() == 0; }

  // Bytes lost: the RX ring was full (the main loop fell behind), the hardware overran before
  // the handler read it, or a write found no room.
  uint64_t rx_ring_drops() const noexcept { return rx_.drops(); }
  uint32_t rx_overruns() const noexcept { return rx_overruns_; }
  uint32_t tx_frames_dropped() const noexcept { return tx_dropped_; }

 private:
  // Below the UARTs nothing runs but the main loop; SysTick is above.
  static constexpr uint8_t kUartIrqPriority = 0x80;

  void kick_transmitter() noexcept {
    uint8_t byte = 0;
    while (hw_.tx_free() && tx_.try_pop(byte)) hw_.tx_write(byte);
  }

  Registers hw_;
  hil::rt::SpscQueue<uint8_t, kRingSize> rx_;  // handler -> main loop
  hil::rt::SpscQueue<uint8_t, kRingSize> tx_;  // main loop -> handler
  volatile uint32_t rx_overruns_ = 0;
  uint32_t tx_dropped_ = 0;
};

}  // namespace hil::mcu::board
