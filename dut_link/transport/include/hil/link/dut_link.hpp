#pragma once
// What the rig loop needs from any DUT link (serial/pty today, SocketCAN next): send a frame,
// receive what arrived, say whether the far side is there, count everything. Each transport keeps
// its own extra statistics behind its concrete type.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hil/link/frames.hpp"
#include "hil/link/link_stats.hpp"

namespace hil::link {

class FrameHandler {
 public:
  virtual ~FrameHandler() = default;
  // rx_time_ns: CLOCK_MONOTONIC when the frame arrived — a kernel receive timestamp where the
  // transport has one (SocketCAN), else the time the bytes were read. RT-safe.
  virtual void on_frame(const Frame& frame, int64_t rx_time_ns) noexcept = 0;
};

class DutLink {
 public:
  virtual ~DutLink() = default;
  // Queue and write one frame; false if it was dropped (counted). RT-safe, never blocks.
  virtual bool send(const Frame& frame) noexcept = 0;
  // Queue and write raw bytes as they are (the rig's fault injection: corrupted frames, garbage);
  // false if dropped or if the transport has no byte stream (CAN). RT-safe, never blocks.
  virtual bool send_bytes(std::span<const uint8_t> /*bytes*/) noexcept { return false; }
  // Deliver every frame that has arrived (bounded work per call). Returns the number delivered.
  // RT-safe, never blocks.
  virtual std::size_t receive(FrameHandler& handler) noexcept = 0;
  virtual LinkState state() const noexcept = 0;
  virtual const LinkStats& stats() const noexcept = 0;
  // Device path or interface name, for reports.
  virtual std::string_view name() const noexcept = 0;
};

}  // namespace hil::link
