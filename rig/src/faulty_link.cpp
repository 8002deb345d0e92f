#include "hil/rig/faulty_link.hpp"

#include <algorithm>

#include "hil/link/frame_codec.hpp"

namespace hil::rig {

void FaultyLink::set_step(int64_t step, int64_t now_ns) noexcept {
  step_ = step;
  now_ns_ = now_ns;
  faults_ = timeline_.link_faults(step);
  const bool cut = faults_.hang_up;
  if (cut_ != nullptr && cut != cut_active_) {
    if (cut) {
      cut_->cut();
      ++injected_.cuts;
    } else {
      cut_->restore();
    }
  }
  cut_active_ = cut;
  if (faults_.garbage != nullptr) {
    // Chunks of 256 bytes, the last one up to 511: none shorter than the smallest frame
    // (FramedLink::send_bytes), as the scenario asks for at least that many bytes.
    std::array<uint8_t, 511> chunk;
    for (uint32_t left = faults_.garbage->count; left > 0;) {
      const uint32_t n = left < chunk.size() ? left : 256u;
      for (uint32_t i = 0; i < n; ++i) chunk[i] = static_cast<uint8_t>(timeline_.random().next());
      if (inner_.send_bytes(std::span<const uint8_t>(chunk.data(), n)))
        injected_.garbage_bytes += n;
      left -= n;
    }
  }
  // A reorder window that closed with a frame held: it goes out now, late rather than lost.
  if (!faults_.reorder && reorder_held_[kToDut]) {
    reorder_held_[kToDut] = false;
    deliver_once(kToDut, reorder_frame_[kToDut], now_ns);
  }
  release_due(kToDut);
}

bool FaultyLink::send(const link::Frame& frame) noexcept {
  Fifo& q = delay_[kToDut];
  const bool delaying = faults_.delay != nullptr && applies(faults_.delay->direction, kToDut);
  if (delaying || !q.empty()) {
    if (q.full()) {
      ++injected_.delay_overflow;
      return false;
    }
    q.slots[q.head % kDelaySlots] = {frame, now_ns_ + (delaying ? faults_.delay->delay_ns : 0)};
    ++q.head;
    if (delaying) ++injected_.delayed_to_dut;
    return true;
  }
  pass_on(kToDut, frame, now_ns_);
  return true;
}

std::size_t FaultyLink::receive(link::FrameHandler& handler) noexcept {
  handler_ = &handler;
  const std::size_t n = inner_.receive(*this);
  if (!faults_.reorder && reorder_held_[kFromDut]) {
    reorder_held_[kFromDut] = false;
    deliver_once(kFromDut, reorder_frame_[kFromDut], now_ns_);
  }
  release_due(kFromDut);
  handler_ = nullptr;
  return n;
}

void FaultyLink::on_frame(const link::Frame& frame, int64_t rx_time_ns) noexcept {
  Fifo& q = delay_[kFromDut];
  const bool delaying = faults_.delay != nullptr && applies(faults_.delay->direction, kFromDut);
  if (delaying || !q.empty()) {
    if (q.full()) {
      ++injected_.delay_overflow;
      return;
    }
    q.slots[q.head % kDelaySlots] = {frame, rx_time_ns + (delaying ? faults_.delay->delay_ns : 0)};
    ++q.head;
    if (delaying) ++injected_.delayed_from_dut;
    return;
  }
  pass_on(kFromDut, frame, rx_time_ns);
}

void FaultyLink::release_due(Dir dir) noexcept {
  Fifo& q = delay_[dir];
  while (!q.empty() && q.slots[q.tail % kDelaySlots].due_ns <= now_ns_) {
    const Held& h = q.slots[q.tail % kDelaySlots];
    // Passed on at the time it is due (this cycle): the frame arrives late, not early.
    pass_on(dir, h.frame, std::max(h.due_ns, now_ns_));
    ++q.tail;
  }
}

void FaultyLink::pass_on(Dir dir, const link::Frame& frame, int64_t time_ns) noexcept {
  if (faults_.down && applies(faults_.down_dir, dir)) {
    ++(dir == kToDut ? injected_.down_to_dut : injected_.down_from_dut);
    return;
  }
  if (faults_.drop != nullptr && applies(faults_.drop->direction, dir)) {
    const uint64_t pos = drop_index_[dir]++ % faults_.drop->of;
    if (pos < faults_.drop->count) {
      ++(dir == kToDut ? injected_.dropped_to_dut : injected_.dropped_from_dut);
      return;
    }
  } else {
    drop_index_[dir] = 0;  // a new drop event starts its blocks afresh
  }
  if (faults_.reorder && applies(faults_.reorder_dir, dir)) {
    if (!reorder_held_[dir]) {
      reorder_held_[dir] = true;
      reorder_frame_[dir] = frame;
      return;
    }
    reorder_held_[dir] = false;
    ++injected_.reordered;
    deliver(dir, frame, time_ns);
    deliver(dir, reorder_frame_[dir], time_ns);
    return;
  }
  deliver(dir, frame, time_ns);
}

void FaultyLink::deliver(Dir dir, const link::Frame& frame, int64_t time_ns) noexcept {
  deliver_once(dir, frame, time_ns);
  if (faults_.duplicate && applies(faults_.duplicate_dir, dir)) {
    ++injected_.duplicated;
    deliver_once(dir, frame, time_ns);
  }
}

void FaultyLink::deliver_once(Dir dir, const link::Frame& frame, int64_t time_ns) noexcept {
  if (dir == kFromDut) {
    if (handler_ != nullptr) handler_->on_frame(frame, time_ns);
    return;
  }
  if (faults_.corrupt != nullptr && frame_index_[dir]++ % faults_.corrupt->count == 0) {
    std::array<uint8_t, link::kMaxEncodedFrameSize> bytes;
    const std::size_t n = link::encode_frame(frame, bytes);
    if (n > 2) {
      // A byte in the middle (never the delimiters), flipped so that it stays non-zero: the
      // frame keeps its length and fails the DUT's CRC (or COBS) check.
      uint8_t& b = bytes[n / 2];
      b = (b ^ 0x55u) != 0 ? static_cast<uint8_t>(b ^ 0x55u) : static_cast<uint8_t>(b ^ 0xAAu);
      if (inner_.send_bytes(std::span<const uint8_t>(bytes.data(), n))) ++injected_.corrupted;
      return;
    }
  }
  inner_.send(frame);
}

}  // namespace hil::rig
