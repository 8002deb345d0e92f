#pragma once
// Interrupt-driven driver of the Arm CMSDK APB UART (one-byte RX and TX holding registers, an RX
// and a TX interrupt): bytes move between the registers and two rings in the interrupt handlers,
// and the main loop only touches the rings. Each ring has one producer and one consumer (the
// handler and the main loop), so they need no lock.
#include <cstddef>
#include <cstdint>
#include <span>

#include "hil/rt/spsc_queue.hpp"
#include "mps2_an386.hpp"

namespace hil::mcu::board {

class CmsdkUart {
 public:
  // 11 ms of a 921600 baud line either way; a console status line (< 600 bytes) fits whole.
  static constexpr std::size_t kRingSize = 1024;

  // 8N1 at `baud` from the `clock_hz` peripheral clock, RX and TX interrupts enabled. Not a
  // constructor: a static object with a constexpr constructor would be initialised data, and its
  // rings would take their size twice (flash and RAM) instead of once in .bss.
  void start(const UartPort& port, uint32_t clock_hz, uint32_t baud) noexcept;

  // Interrupt handlers.
  void on_rx_interrupt() noexcept;
  void on_tx_interrupt() noexcept;

  // Main loop: takes up to out.size() received bytes; returns how many.
  std::size_t read(std::span<uint8_t> out) noexcept;
  // Main loop: queues all of `bytes`, or none when the TX ring has no room for all (a frame is
  // never sent in part); false and counted then.
  bool write(std::span<const uint8_t> bytes) noexcept;
  bool rx_pending() const noexcept { return rx_.size() > 0; }

  // Bytes lost: the RX ring was full (the main loop fell behind), the holding register was
  // overwritten before the handler read it, or a write found no room.
  uint64_t rx_ring_drops() const noexcept { return rx_.drops(); }
  uint32_t rx_overruns() const noexcept { return rx_overruns_; }
  uint32_t tx_frames_dropped() const noexcept { return tx_dropped_; }

 private:
  void kick_transmitter() noexcept;

  uintptr_t base_ = 0;
  hil::rt::SpscQueue<uint8_t, kRingSize> rx_;  // handler -> main loop
  hil::rt::SpscQueue<uint8_t, kRingSize> tx_;  // main loop -> handler
  volatile uint32_t rx_overruns_ = 0;
  uint32_t tx_dropped_ = 0;
};

}  // namespace hil::mcu::board
