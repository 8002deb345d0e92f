#pragma once
// Fixed-size histogram of durations with 1 µs bins (cyclictest's resolution) plus an overflow bin.
// record() is RT-safe: no allocation, O(1). Percentiles are computed on demand off the loop thread.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

namespace hil::rt {

template <std::size_t Bins>
class LatencyHistogram {
 public:
  static constexpr int64_t kBinWidthNs = 1000;

  void record(int64_t value_ns) noexcept {
    const int64_t v = std::max<int64_t>(value_ns, 0);
    const auto bin = static_cast<std::size_t>(v / kBinWidthNs);
    if (bin < Bins) {
      ++bins_[bin];
    } else {
      ++overflow_;
    }
    ++count_;
    sum_ns_ += v;
    min_ns_ = std::min(min_ns_, value_ns);
    max_ns_ = std::max(max_ns_, value_ns);
  }

  // Merging histograms from elsewhere (cyclictest's histfile, another run): n samples in bin i,
  // counted at the bin's centre for the mean; the true extremes are given separately.
  // Overflow samples (i >= Bins) go to add_overflow() at the range edge.
  void add_bin_count(std::size_t i, uint64_t n) noexcept {
    if (n == 0) return;
    if (i >= Bins) {
      add_overflow(n, static_cast<int64_t>(Bins) * kBinWidthNs);
      return;
    }
    const int64_t lower = static_cast<int64_t>(i) * kBinWidthNs;
    bins_[i] += n;
    count_ += n;
    sum_ns_ += (lower + kBinWidthNs / 2) * static_cast<int64_t>(n);
    min_ns_ = std::min(min_ns_, lower);
    max_ns_ = std::max(max_ns_, lower + kBinWidthNs / 2);
  }
  // n samples known only to be >= at_least_ns: counted in the overflow bin and in the mean at
  // at_least_ns (a lower bound); min and max are left alone, the real ones come from
  // note_extremes(), so a merged histogram never invents a maximum.
  void add_overflow(uint64_t n, int64_t at_least_ns) noexcept {
    overflow_ += n;
    count_ += n;
    sum_ns_ += at_least_ns * static_cast<int64_t>(n);
  }
  void note_extremes(int64_t min_ns, int64_t max_ns) noexcept {
    min_ns_ = std::min(min_ns_, min_ns);
    max_ns_ = std::max(max_ns_, max_ns);
  }

  // RT-safe (no large temporary on the stack).
  void reset() noexcept {
    bins_.fill(0);
    overflow_ = 0;
    count_ = 0;
    sum_ns_ = 0;
    min_ns_ = std::numeric_limits<int64_t>::max();
    max_ns_ = std::numeric_limits<int64_t>::min();
  }

  uint64_t count() const noexcept { return count_; }
  uint64_t overflow() const noexcept { return overflow_; }
  int64_t min_ns() const noexcept { return count_ ? min_ns_ : 0; }
  int64_t max_ns() const noexcept { return count_ ? max_ns_ : 0; }
  double mean_ns() const noexcept {
    return count_ ? static_cast<double>(sum_ns_) / static_cast<double>(count_) : 0.0;
  }
  uint64_t bin(std::size_t i) const noexcept { return bins_[i]; }
  std::span<const uint64_t> bins() const noexcept { return bins_; }
  static constexpr std::size_t bin_count() noexcept { return Bins; }

  // Upper edge of the bin holding the p-quantile (p in [0,1]); a sample in the overflow bin reports
  // the true maximum, so a percentile never understates a latency.
  int64_t percentile_ns(double p) const noexcept {
    if (count_ == 0) return 0;
    const double target = p * static_cast<double>(count_);
    uint64_t seen = 0;
    for (std::size_t i = 0; i < Bins; ++i) {
      seen += bins_[i];
      if (static_cast<double>(seen) >= target && seen > 0) {
        return std::min(static_cast<int64_t>(i + 1) * kBinWidthNs, max_ns_);
      }
    }
    return max_ns_;
  }

 private:
  std::array<uint64_t, Bins> bins_{};
  uint64_t overflow_ = 0;
  uint64_t count_ = 0;
  int64_t sum_ns_ = 0;
  int64_t min_ns_ = std::numeric_limits<int64_t>::max();
  int64_t max_ns_ = std::numeric_limits<int64_t>::min();
};

}  // namespace hil::rt
