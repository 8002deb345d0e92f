#pragma once
// Percentile summaries of latency histograms, and the 1 Hz timing snapshot the loop exports
// through a lock-free queue. Summaries are computed in one pass over the buckets up to the largest
// sample, so the cost is bounded by LatencyHistogram::kBucketCount (7300 additions).
#include <algorithm>
#include <array>
#include <cstdint>

#include "hil/rt/latency_histogram.hpp"

namespace hil::rt {

struct TimingSummary {
  uint64_t count = 0;
  int64_t min_ns = 0, mean_ns = 0, p50_ns = 0, p99_ns = 0, p999_ns = 0, p9999_ns = 0, max_ns = 0;
};

// RT-safe. Percentiles as LatencyHistogram::percentile_ns (bucket upper bound, clamped to the true
// extremes), all four in one pass over the buckets up to the maximum.
inline TimingSummary summarize(const LatencyHistogram& h) noexcept {
  TimingSummary s;
  s.count = h.count();
  if (s.count == 0) return s;
  s.min_ns = h.min_ns();
  s.max_ns = h.max_ns();
  s.mean_ns = static_cast<int64_t>(h.mean_ns());
  constexpr std::array<double, 4> kQuantiles{0.50, 0.99, 0.999, 0.9999};
  std::array<int64_t*, 4> out{&s.p50_ns, &s.p99_ns, &s.p999_ns, &s.p9999_ns};
  std::size_t next = 0;
  uint64_t seen = 0;
  const std::size_t last = LatencyHistogram::bucket_of(s.max_ns);
  for (std::size_t b = 0; b <= last && next < kQuantiles.size(); ++b) {
    seen += h.bucket(b);
    while (next < kQuantiles.size() &&
           static_cast<double>(seen) >= kQuantiles[next] * static_cast<double>(s.count) &&
           seen > 0) {
      *out[next++] = std::clamp(LatencyHistogram::bucket_upper_ns(b), s.min_ns, s.max_ns);
    }
  }
  for (; next < kQuantiles.size(); ++next) *out[next] = s.max_ns;  // among merged overflows
  return s;
}

struct TaskTimingSnapshot {
  std::array<char, 16> name{};
  TimingSummary exec;  // since start
  uint64_t runs = 0, overruns = 0;
  int64_t period_min_ns = 0, period_max_ns = 0;
};

struct TimingSnapshot {
  uint64_t seq = 0;
  int64_t time_ns = 0;
  TimingSummary wakeup_interval;  // wake-up latency over the last interval (1 s)
  TimingSummary wakeup_total;     // since start
  uint64_t cycles = 0, overruns = 0, skipped_periods = 0;
  uint8_t task_count = 0;
  std::array<TaskTimingSnapshot, 8> tasks{};
};

}  // namespace hil::rt
