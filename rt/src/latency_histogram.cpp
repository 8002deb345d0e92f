#include "hil/rt/latency_histogram.hpp"

#include <cmath>

namespace hil::rt {
namespace {

constexpr int64_t kInt64Max = std::numeric_limits<int64_t>::max();

uint64_t saturating_add(uint64_t a, uint64_t b) noexcept {
  uint64_t r = 0;
  return __builtin_add_overflow(a, b, &r) ? std::numeric_limits<uint64_t>::max() : r;
}

// First unit (1000/1024 ns) of bucket b.
uint64_t bucket_lower_units(std::size_t b) noexcept {
  if (b < LatencyHistogram::kExactLimit) return b;
  const uint64_t i = b - LatencyHistogram::kExactLimit;
  const uint64_t octave = i / LatencyHistogram::kSubBuckets;
  const uint64_t sub = i % LatencyHistogram::kSubBuckets;
  return (LatencyHistogram::kSubBuckets + sub) << (octave + 1);
}

// Smallest ns value v with floor(v * 1024 / 1000) >= x, i.e. ceil(x * 1000 / 1024), saturated.
int64_t first_ns_of_units(uint64_t x) noexcept {
  const uint64_t q = x / 1024, r = x % 1024;
  const uint64_t ns = q * 1000 + (r * 1000 + 1023) / 1024;  // q < 2^54: no wrap
  return ns > static_cast<uint64_t>(kInt64Max) ? kInt64Max : static_cast<int64_t>(ns);
}

}  // namespace

int64_t LatencyHistogram::bucket_lower_ns(std::size_t b) noexcept {
  return first_ns_of_units(bucket_lower_units(b));
}

int64_t LatencyHistogram::bucket_upper_ns(std::size_t b) noexcept {
  if (b + 1 >= kBucketCount) return kInt64Max;
  return bucket_lower_ns(b + 1) - 1;
}

void LatencyHistogram::add_bin_count(uint64_t us, uint64_t n) noexcept {
  if (n == 0) return;
  // Bins past INT64_MAX ns cannot hold a duration: they saturate into the top bucket.
  constexpr uint64_t kMaxUs = static_cast<uint64_t>(kInt64Max) / 1000 - 1;
  const int64_t lower_ns = static_cast<int64_t>(std::min(us, kMaxUs) * 1000);
  const std::size_t b = bucket_of(lower_ns + 999);
  buckets_[b] = saturating_add(buckets_[b], n);
  count_ = saturating_add(count_, n);
  sum_ns_ += static_cast<double>(lower_ns + 500) * static_cast<double>(n);
  min_ns_ = std::min(min_ns_, lower_ns);
  max_ns_ = std::max(max_ns_, lower_ns + 500);
}

void LatencyHistogram::add_overflow(uint64_t n, int64_t at_least_ns) noexcept {
  if (n == 0) return;
  overflow_ = saturating_add(overflow_, n);
  count_ = saturating_add(count_, n);
  sum_ns_ += static_cast<double>(std::max<int64_t>(at_least_ns, 0)) * static_cast<double>(n);
}

void LatencyHistogram::merge(const LatencyHistogram& other) noexcept {
  if (other.count_ == 0) return;
  for (std::size_t b = 0; b < kBucketCount; ++b) {
    buckets_[b] = saturating_add(buckets_[b], other.buckets_[b]);
  }
  overflow_ = saturating_add(overflow_, other.overflow_);
  count_ = saturating_add(count_, other.count_);
  negative_ = saturating_add(negative_, other.negative_);
  sum_ns_ += other.sum_ns_;
  note_extremes(other.min_ns_, other.max_ns_);
}

int64_t LatencyHistogram::percentile_ns(double q) const noexcept {
  if (count_ == 0) return 0;
  q = std::isnan(q) ? 1.0 : std::clamp(q, 0.0, 1.0);
  const double target = std::ceil(q * static_cast<double>(count_));
  const uint64_t rank = target < 1.0                            ? 1
                        : target >= static_cast<double>(count_) ? count_
                                                                : static_cast<uint64_t>(target);
  uint64_t seen = 0;
  const std::size_t last = bucket_of(max_ns_);  // nothing above the maximum
  for (std::size_t b = 0; b <= last; ++b) {
    seen = saturating_add(seen, buckets_[b]);
    if (seen >= rank) return std::clamp(bucket_upper_ns(b), min_ns_, max_ns_);
  }
  return max_ns_;  // among the merged overflow samples
}

}  // namespace hil::rt
