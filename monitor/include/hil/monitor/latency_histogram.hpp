#pragma once
// Log-linear histogram of durations in nanoseconds for percentiles over long runs (10 kHz for an
// hour would be 36 M values; this is a fixed 15 KiB). Values below 64 ns are exact; above, each
// power of two has 32 buckets, so a percentile is within ~3 % of the true value. max() is exact.

#include <array>
#include <cstddef>
#include <cstdint>

namespace hil::monitor {

class LatencyHistogram {
 public:
  // RT-safe. Negative values (clock skew, cannot happen on one host) are counted as 0 and in
  // negative().
  void add(int64_t value_ns) noexcept;
  // Empties the histogram in place (RT-safe: no temporary on the stack).
  void reset() noexcept {
    buckets_.fill(0);
    count_ = negative_ = 0;
    min_ = max_ = 0;
  }

  uint64_t count() const noexcept { return count_; }
  uint64_t negative() const noexcept { return negative_; }
  int64_t min() const noexcept { return count_ ? min_ : 0; }
  int64_t max() const noexcept { return count_ ? max_ : 0; }
  // Smallest bucket upper bound (capped at max()) with at least fraction q of the values at or
  // below it; q in [0, 1]. 0 if empty.
  int64_t percentile(double q) const noexcept;

  static constexpr int kSubBucketBits = 5;
  static constexpr std::size_t kExactLimit = std::size_t{2} << kSubBucketBits;  // 64
  static constexpr std::size_t kBucketCount =
      kExactLimit + (63 - (kSubBucketBits + 1)) * (std::size_t{1} << kSubBucketBits);

  static std::size_t bucket_of(int64_t value_ns) noexcept;
  static int64_t bucket_upper_bound(std::size_t bucket) noexcept;

 private:
  std::array<uint64_t, kBucketCount> buckets_{};
  uint64_t count_ = 0, negative_ = 0;
  int64_t min_ = 0, max_ = 0;
};

}  // namespace hil::monitor
