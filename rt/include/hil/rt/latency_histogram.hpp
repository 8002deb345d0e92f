#pragma once
// The one latency histogram (issue 12): log-linear over the whole int64 range in a fixed 57 KiB.
//
// Values are counted in units of 1000/1024 ns (x = floor(ns * 1024 / 1000)), so every whole
// microsecond is a bucket boundary: a bucket never straddles two of cyclictest's 1 µs bins.
// Below 256 units (250 ns) each unit is its own bucket (every ns value exact); above, each power
// of two has 128 buckets, so a bucket is at most 1/128 (0.8 %) of its values wide. Buckets are
// <= 1 µs wide below 128 µs (cyclictest files are exact there), wider above (docs/timing.md).
//
// record() is RT-safe: O(1), no allocation, no lock. Percentiles walk the buckets off the
// critical path (or once a second on the loop thread, bounded by kBucketCount).
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace hil::rt {

namespace histogram_detail {
inline constexpr int kSubBucketBits = 7;
inline constexpr uint64_t kSubBuckets = uint64_t{1} << kSubBucketBits;  // 128 per octave
inline constexpr uint64_t kExactLimit = kSubBuckets * 2;                // 256 units

constexpr std::size_t bucket_of(int64_t value_ns) noexcept {
  if (value_ns <= 0) return 0;
  const auto v = static_cast<uint64_t>(value_ns);
  const uint64_t x = (v / 1000) * 1024 + (v % 1000) * 1024 / 1000;  // no overflow: < 2^64
  if (x < kExactLimit) return static_cast<std::size_t>(x);
  const int msb = 63 - std::countl_zero(x);
  const int shift = msb - kSubBucketBits;
  const uint64_t sub = (x >> shift) - kSubBuckets;
  return static_cast<std::size_t>(
      kExactLimit + static_cast<uint64_t>(msb - kSubBucketBits - 1) * kSubBuckets + sub);
}
}  // namespace histogram_detail

class LatencyHistogram {
 public:
  static constexpr int kSubBucketBits = histogram_detail::kSubBucketBits;
  static constexpr uint64_t kSubBuckets = histogram_detail::kSubBuckets;
  static constexpr uint64_t kExactLimit = histogram_detail::kExactLimit;
  // INT64_MAX ns is 1.034 * 2^63 units: the last octave (msb 63) is only partly reachable.
  static constexpr std::size_t kBucketCount =
      histogram_detail::bucket_of(std::numeric_limits<int64_t>::max()) + 1;  // 7300

  // RT-safe. Negative values (clock skew) are counted in bucket 0 and in negative(); min_ns()
  // keeps the true value.
  void record(int64_t value_ns) noexcept {
    if (value_ns < 0) ++negative_;
    ++buckets_[bucket_of(value_ns)];
    ++count_;
    sum_ns_ += static_cast<double>(std::max<int64_t>(value_ns, 0));
    min_ns_ = std::min(min_ns_, value_ns);
    max_ns_ = std::max(max_ns_, value_ns);
  }

  // Merging histograms from elsewhere (cyclictest's histfile, another run). All counts saturate
  // at UINT64_MAX instead of wrapping.
  // n samples in the 1 µs bin [us, us + 1): counted in the bucket of the bin's last ns (so a
  // percentile reports at most the bin's upper edge, as cyclictest's bins do) and at the bin's
  // centre for the mean; min/max move to the bin's lower edge / centre only (the true extremes
  // come from note_extremes()).
  void add_bin_count(uint64_t us, uint64_t n) noexcept;
  // n samples known only to be >= at_least_ns (cyclictest's overflows): they rank above every
  // bucket (a percentile among them reports max_ns()), count in the mean at at_least_ns (a lower
  // bound), and leave min and max alone, so a merged histogram never invents a maximum.
  void add_overflow(uint64_t n, int64_t at_least_ns) noexcept;
  void note_extremes(int64_t min_ns, int64_t max_ns) noexcept {
    min_ns_ = std::min(min_ns_, min_ns);
    max_ns_ = std::max(max_ns_, max_ns);
  }
  // Adds every sample of `other` (bench-timing sums its rounds).
  void merge(const LatencyHistogram& other) noexcept;

  // RT-safe (in place, no temporary on the stack).
  void reset() noexcept {
    buckets_.fill(0);
    overflow_ = count_ = negative_ = 0;
    sum_ns_ = 0.0;
    min_ns_ = std::numeric_limits<int64_t>::max();
    max_ns_ = std::numeric_limits<int64_t>::min();
  }

  uint64_t count() const noexcept { return count_; }
  uint64_t overflow() const noexcept { return overflow_; }  // merged lower-bound-only samples
  uint64_t negative() const noexcept { return negative_; }
  int64_t min_ns() const noexcept { return count_ ? min_ns_ : 0; }
  int64_t max_ns() const noexcept { return count_ ? max_ns_ : 0; }
  double mean_ns() const noexcept { return count_ ? sum_ns_ / static_cast<double>(count_) : 0.0; }
  // Smallest bucket upper bound with at least fraction q (clamped to [0, 1]) of the samples at or
  // below it, clamped to [min_ns(), max_ns()]: never below the true quantile, at most one bucket
  // (<= 0.8 %, <= 1 µs below 128 µs) above it. 0 if empty.
  int64_t percentile_ns(double q) const noexcept;

  uint64_t bucket(std::size_t b) const noexcept { return buckets_[b]; }
  static constexpr std::size_t bucket_of(int64_t value_ns) noexcept {
    return histogram_detail::bucket_of(value_ns);
  }
  // Smallest and largest ns value in the bucket (lower > upper for the few empty unit buckets
  // below 250 ns, which hold no whole ns).
  static int64_t bucket_lower_ns(std::size_t b) noexcept;
  static int64_t bucket_upper_ns(std::size_t b) noexcept;

 private:
  std::array<uint64_t, kBucketCount> buckets_{};
  uint64_t overflow_ = 0, count_ = 0, negative_ = 0;
  double sum_ns_ = 0.0;  // a double: no overflow for any input; exact below 2^53 ns
  int64_t min_ns_ = std::numeric_limits<int64_t>::max();
  int64_t max_ns_ = std::numeric_limits<int64_t>::min();
};

}  // namespace hil::rt
