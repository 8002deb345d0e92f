#pragma once
// Classifies the sequence numbers of one sender's samples: in order, after a gap, late (out of
// order, filling an earlier gap) or duplicate. DDS does not report samples overwritten in a
// keep-last history, so these counts are how the monitor sees losses.
//
// 64-bit and wrap-free: a sender never wraps a uint64_t, so a number below the highest seen is
// late or a duplicate, never a wrap (0 after UINT64_MAX is late, not "next").

#include <array>
#include <cstdint>

namespace hil::monitor {

class SequenceTracker {
 public:
  enum class Arrival { kFirst, kNext, kAfterGap, kLate, kDuplicate };

  // Numbers this far below the highest seen can still be told apart (late vs duplicate).
  static constexpr uint64_t kWindow = 1024;

  // RT-safe: no allocation, at most kWindow bit operations.
  Arrival observe(uint64_t seq) noexcept;

  bool empty() const noexcept { return received_ == 0; }
  uint64_t received() const noexcept { return received_; }  // all observed, duplicates included
  uint64_t first_seq() const noexcept { return first_; }    // first observed
  uint64_t highest_seq() const noexcept { return highest_; }
  // Number of jumps forward by more than one.
  uint64_t gap_events() const noexcept { return gap_events_; }
  // Numbers skipped by gaps and not (yet) received late.
  uint64_t missing() const noexcept { return missing_; }
  uint64_t duplicates() const noexcept { return duplicates_; }
  // Arrivals below the highest number seen that were not duplicates. Those older than kWindow
  // cannot be checked and are counted here without reducing missing().
  uint64_t late() const noexcept { return late_; }

 private:
  bool seen(uint64_t seq) const noexcept;
  void mark(uint64_t seq) noexcept;
  void clear(uint64_t seq) noexcept;

  uint64_t received_ = 0, first_ = 0, highest_ = 0;
  uint64_t gap_events_ = 0, missing_ = 0, duplicates_ = 0, late_ = 0;
  std::array<uint64_t, kWindow / 64> seen_bits_{};  // ring: bit seq % kWindow
};

}  // namespace hil::monitor
