#include <gtest/gtest.h>

#include "hil/rt/latency_histogram.hpp"

namespace {

TEST(LatencyHistogram, PercentilesUseUpperBinEdgeAndTrueMax) {
  auto h = std::make_unique<hil::rt::LatencyHistogram<100>>();
  // 990 samples at 5.5 us, 9 at 40.2 us, 1 at 2 ms (overflow).
  for (int i = 0; i < 990; ++i) h->record(5'500);
  for (int i = 0; i < 9; ++i) h->record(40'200);
  h->record(2'000'000);
  EXPECT_EQ(h->count(), 1000u);
  EXPECT_EQ(h->overflow(), 1u);
  EXPECT_EQ(h->min_ns(), 5'500);
  EXPECT_EQ(h->max_ns(), 2'000'000);
  EXPECT_EQ(h->percentile_ns(0.5), 6'000);   // bin [5,6) us reports 6 us
  EXPECT_EQ(h->percentile_ns(0.99), 6'000);  // 990th sample is still 5.5 us
  EXPECT_EQ(h->percentile_ns(0.995), 41'000);
  EXPECT_EQ(h->percentile_ns(0.9999), 2'000'000);  // overflow: the true max, never understated
  EXPECT_NEAR(h->mean_ns(), (990 * 5'500.0 + 9 * 40'200.0 + 2e6) / 1000.0, 1e-6);
}

TEST(LatencyHistogram, NegativeValuesCountInFirstBinButKeepTheirMin) {
  hil::rt::LatencyHistogram<10> h;
  h.record(-300);
  EXPECT_EQ(h.bin(0), 1u);
  EXPECT_EQ(h.min_ns(), -300);
}

TEST(LatencyHistogram, EmptyIsZero) {
  hil::rt::LatencyHistogram<10> h;
  EXPECT_EQ(h.percentile_ns(0.99), 0);
  EXPECT_EQ(h.max_ns(), 0);
}

// Merged overflow samples have unknown values: they must not invent a maximum or a mean beyond
// the histogram's range (the true extremes come separately).
TEST(LatencyHistogram, MergedOverflowCountsAtTheRangeEdgeWithoutInventingAMaximum) {
  hil::rt::LatencyHistogram<10> h;
  h.add_bin_count(2, 1);
  h.add_bin_count(10, 3);  // overflow
  EXPECT_EQ(h.count(), 4u);
  EXPECT_EQ(h.overflow(), 3u);
  EXPECT_EQ(h.max_ns(), 2'500) << "the overflow's values are unknown: no invented maximum";
  EXPECT_DOUBLE_EQ(h.mean_ns(), (2'500.0 + 3 * 10'000.0) / 4);
  h.note_extremes(2'100, 37'000);
  EXPECT_EQ(h.max_ns(), 37'000);
  EXPECT_EQ(h.percentile_ns(0.99), 37'000);
}

}  // namespace
