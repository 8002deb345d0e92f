#include "hil/monitor/latency_histogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace hil::monitor {

namespace {
constexpr std::size_t kSubBuckets = std::size_t{1} << LatencyHistogram::kSubBucketBits;  // 32
constexpr int kFirstOctaveMsb = LatencyHistogram::kSubBucketBits + 1;                    // 6
}  // namespace

std::size_t LatencyHistogram::bucket_of(int64_t value_ns) noexcept {
  if (value_ns < 0) return 0;
  const auto v = static_cast<uint64_t>(value_ns);
  if (v < kExactLimit) return static_cast<std::size_t>(v);
  const int msb = 63 - std::countl_zero(v);
  const int shift = msb - kSubBucketBits;
  const std::size_t sub = static_cast<std::size_t>(v >> shift) - kSubBuckets;
  return kExactLimit + static_cast<std::size_t>(msb - kFirstOctaveMsb) * kSubBuckets + sub;
}

int64_t LatencyHistogram::bucket_upper_bound(std::size_t bucket) noexcept {
  if (bucket < kExactLimit) return static_cast<int64_t>(bucket);
  const std::size_t octave = (bucket - kExactLimit) / kSubBuckets;
  const std::size_t sub = (bucket - kExactLimit) % kSubBuckets;
  const int shift = static_cast<int>(octave) + kFirstOctaveMsb - kSubBucketBits;
  const uint64_t lower = static_cast<uint64_t>(kSubBuckets + sub) << shift;
  return static_cast<int64_t>(lower + ((uint64_t{1} << shift) - 1));
}

void LatencyHistogram::add(int64_t value_ns) noexcept {
  if (value_ns < 0) {
    ++negative_;
    value_ns = 0;
  }
  ++buckets_[bucket_of(value_ns)];
  if (count_ == 0) {
    min_ = max_ = value_ns;
  } else {
    min_ = std::min(min_, value_ns);
    max_ = std::max(max_, value_ns);
  }
  ++count_;
}

int64_t LatencyHistogram::percentile(double q) const noexcept {
  if (count_ == 0) return 0;
  q = std::clamp(q, 0.0, 1.0);
  const auto rank =
      std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(q * static_cast<double>(count_))));
  uint64_t cumulative = 0;
  for (std::size_t b = 0; b < kBucketCount; ++b) {
    cumulative += buckets_[b];
    if (cumulative >= rank) return std::clamp(bucket_upper_bound(b), min_, max_);
  }
  return max_;
}

}  // namespace hil::monitor
