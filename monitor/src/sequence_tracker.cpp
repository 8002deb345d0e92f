#include "hil/monitor/sequence_tracker.hpp"

namespace hil::monitor {

bool SequenceTracker::seen(uint64_t seq) const noexcept {
  const uint64_t bit = seq % kWindow;
  return (seen_bits_[bit / 64] >> (bit % 64)) & 1U;
}

void SequenceTracker::mark(uint64_t seq) noexcept {
  const uint64_t bit = seq % kWindow;
  seen_bits_[bit / 64] |= uint64_t{1} << (bit % 64);
}

void SequenceTracker::clear(uint64_t seq) noexcept {
  const uint64_t bit = seq % kWindow;
  seen_bits_[bit / 64] &= ~(uint64_t{1} << (bit % 64));
}

SequenceTracker::Arrival SequenceTracker::observe(uint64_t seq) noexcept {
  ++received_;
  if (received_ == 1) {
    first_ = highest_ = seq;
    mark(seq);
    return Arrival::kFirst;
  }
  if (seq > highest_) {
    // Written as a difference so that nothing overflows near UINT64_MAX.
    const uint64_t step = seq - highest_;
    // The ring slots of the numbers we step over now stand for numbers not seen yet.
    if (step >= kWindow) {
      seen_bits_.fill(0);
    } else {
      for (uint64_t s = highest_ + 1; s != seq; ++s) clear(s);
    }
    highest_ = seq;
    mark(seq);
    if (step == 1) return Arrival::kNext;
    ++gap_events_;
    missing_ += step - 1;
    return Arrival::kAfterGap;
  }
  // seq <= highest_: a duplicate or a late arrival.
  if (highest_ - seq < kWindow) {
    if (seen(seq)) {
      ++duplicates_;
      return Arrival::kDuplicate;
    }
    mark(seq);
    // Numbers below the first one were never counted missing.
    if (seq > first_) --missing_;
  }
  ++late_;
  return Arrival::kLate;
}

}  // namespace hil::monitor
