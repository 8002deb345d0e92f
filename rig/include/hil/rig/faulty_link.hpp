#pragma once
// The rig's failure-insertion unit on the wire: a DutLink around the real one that applies the
// timeline's link faults (FaultTimeline::link_faults) to the frames in both directions. The loop
// tells it the plant step once per cycle (set_step) before it receives and sends.
//
// What each fault does (docs/scenarios.md):
// - drop k of n: in each block of n frames in a direction, frames 0..k-1 are lost;
// - delay T: frames held in a FIFO of kDelaySlots and passed on once T has passed (their receive
//   time is the time they are passed on: the DUT's answer is late by T, as on a slow wire);
// - duplicate: each frame passed on twice; reorder: each pair of frames passed on swapped;
// - corrupt (to the DUT, serial links): every n-th frame encoded, one byte flipped, sent raw;
// - garbage (to the DUT, serial links): a burst of pseudo-random bytes at the event's start;
// - down: nothing sent, everything received discarded; with hang_up and a LinkCut attached
//   (a pty), the real link is cut too.
// Frames a fault removes count in stats().tx_dropped only if the real link dropped them: the
// injected losses are in injected(), so a report tells the link's own errors from the injected.
#include <array>
#include <cstdint>

#include "hil/link/dut_link.hpp"
#include "hil/rig/fault_timeline.hpp"

namespace hil::rig {

struct InjectedLinkFaults {
  uint64_t dropped_to_dut = 0, dropped_from_dut = 0;
  uint64_t delayed_to_dut = 0, delayed_from_dut = 0;
  uint64_t duplicated = 0, reordered = 0, corrupted = 0, garbage_bytes = 0;
  uint64_t down_to_dut = 0, down_from_dut = 0;
  uint64_t delay_overflow = 0;  // frames lost because the delay FIFO was full
  uint64_t cuts = 0;            // link_down events passed to the LinkCut (a pty hang-up each)
};

// The real cut behind a link_down event with hang_up (PtyHangup: the pty hung up). cut() is
// called on the event's first cycle, restore() on the first cycle after it; both RT-safe.
class LinkCut {
 public:
  virtual ~LinkCut() = default;
  virtual void cut() noexcept = 0;
  virtual void restore() noexcept = 0;
};

class FaultyLink final : public link::DutLink, private link::FrameHandler {
 public:
  static constexpr std::size_t kDelaySlots = 512;

  // `timeline` may have no link events: the link then passes everything through untouched.
  FaultyLink(link::DutLink& inner, FaultTimeline& timeline) noexcept
      : inner_(inner), timeline_(timeline) {}

  // RT-safe. The plant step and the time of this cycle; releases delayed frames that are due.
  void set_step(int64_t step, int64_t now_ns) noexcept;

  bool send(const link::Frame& frame) noexcept override;
  std::size_t receive(link::FrameHandler& handler) noexcept override;
  bool send_bytes(std::span<const uint8_t> bytes) noexcept override {
    return inner_.send_bytes(bytes);
  }
  link::LinkState state() const noexcept override { return inner_.state(); }
  const link::LinkStats& stats() const noexcept override { return inner_.stats(); }
  std::string_view name() const noexcept override { return inner_.name(); }

  const InjectedLinkFaults& injected() const noexcept { return injected_; }
  // Set-up only: link_down events with hang_up also cut the real link through `cut`.
  void attach_cut(LinkCut* cut) noexcept { cut_ = cut; }

 private:
  enum Dir : uint8_t { kToDut = 0, kFromDut = 1 };
  struct Held {
    link::Frame frame;
    int64_t due_ns = 0;
  };
  struct Fifo {
    std::array<Held, kDelaySlots> slots{};
    uint32_t head = 0, tail = 0;  // head - tail = frames held
    bool full() const noexcept { return head - tail == kDelaySlots; }
    bool empty() const noexcept { return head == tail; }
  };
  static bool applies(LinkDirection d, Dir dir) noexcept {
    return d == LinkDirection::kBoth || (d == LinkDirection::kToDut) == (dir == kToDut);
  }
  void on_frame(const link::Frame& frame, int64_t rx_time_ns) noexcept override;
  // The faults after the delay stage: drop, duplicate, reorder, corrupt, then out.
  void pass_on(Dir dir, const link::Frame& frame, int64_t time_ns) noexcept;
  void deliver(Dir dir, const link::Frame& frame, int64_t time_ns) noexcept;
  void deliver_once(Dir dir, const link::Frame& frame, int64_t time_ns) noexcept;
  void release_due(Dir dir) noexcept;

  link::DutLink& inner_;
  FaultTimeline& timeline_;
  FaultTimeline::LinkFaults faults_{};
  int64_t step_ = 0, now_ns_ = 0;
  link::FrameHandler* handler_ = nullptr;  // during receive()
  std::array<Fifo, 2> delay_{};
  std::array<uint64_t, 2> drop_index_{};   // position in the current drop block
  std::array<uint64_t, 2> frame_index_{};  // frames seen by the corrupt stage
  std::array<bool, 2> reorder_held_{};
  std::array<link::Frame, 2> reorder_frame_{};
  InjectedLinkFaults injected_;
  LinkCut* cut_ = nullptr;
  bool cut_active_ = false;
};

}  // namespace hil::rig
