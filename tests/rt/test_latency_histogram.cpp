// The one latency histogram (rt/include/hil/rt/latency_histogram.hpp): the former rt (1 µs bins)
// and monitor (log-linear) tests, adapted to its resolution, plus its own bucket invariants.
#include "hil/rt/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <memory>

#include "alloc_counter.hpp"

namespace hil::rt {
namespace {

using H = LatencyHistogram;

// A percentile is never below the true value and at most one bucket (1/128) above it.
::testing::AssertionResult within_one_bucket(int64_t got, int64_t want) {
  if (got >= want && got <= want + want / 128 + 1) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << got << " is not in [" << want << ", " << want + want / 128 + 1 << "]";
}

TEST(LatencyHistogram, PercentilesUseTheUpperBucketBoundAndTrueMax) {
  auto h = std::make_unique<H>();
  // 990 samples at 5.5 us, 9 at 40.2 us, 1 at 2 ms.
  for (int i = 0; i < 990; ++i) h->record(5'500);
  for (int i = 0; i < 9; ++i) h->record(40'200);
  h->record(2'000'000);
  EXPECT_EQ(h->count(), 1000u);
  EXPECT_EQ(h->overflow(), 0u) << "record() covers the whole range";
  EXPECT_EQ(h->min_ns(), 5'500);
  EXPECT_EQ(h->max_ns(), 2'000'000);
  EXPECT_TRUE(within_one_bucket(h->percentile_ns(0.5), 5'500));
  EXPECT_TRUE(within_one_bucket(h->percentile_ns(0.99), 5'500));  // 990th sample is still 5.5 us
  EXPECT_LT(h->percentile_ns(0.99), 6'000) << "finer than the former 1 us bins";
  EXPECT_TRUE(within_one_bucket(h->percentile_ns(0.995), 40'200));
  EXPECT_EQ(h->percentile_ns(0.9999), 2'000'000);  // capped at the true max, never understated
  EXPECT_NEAR(h->mean_ns(), (990 * 5'500.0 + 9 * 40'200.0 + 2e6) / 1000.0, 1e-6);
}

TEST(LatencyHistogram, NegativeValuesCountInBucketZeroAndKeepTheirMin) {
  H h;
  h.record(-300);
  EXPECT_EQ(h.bucket(0), 1u);
  EXPECT_EQ(h.negative(), 1u);
  EXPECT_EQ(h.min_ns(), -300);
  h.record(10);
  EXPECT_EQ(h.count(), 2u);
  EXPECT_EQ(h.negative(), 1u);
}

TEST(LatencyHistogram, EmptyIsZero) {
  H h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile_ns(0.99), 0);
  EXPECT_EQ(h.max_ns(), 0);
  EXPECT_EQ(h.min_ns(), 0);
  EXPECT_EQ(h.mean_ns(), 0.0);
}

TEST(LatencyHistogram, SmallValuesAreExact) {
  H h;
  for (int64_t v = 1; v <= 60; ++v) h.record(v);
  EXPECT_EQ(h.percentile_ns(0.5), 30);
  EXPECT_EQ(h.percentile_ns(1.0), 60);
  EXPECT_EQ(h.percentile_ns(0.0), 1);
  EXPECT_EQ(h.min_ns(), 1);
  EXPECT_EQ(h.max_ns(), 60);
}

TEST(LatencyHistogram, PercentilesWithinBucketResolution) {
  H h;
  // 1 us .. 1000 us in 1 us steps: p50 = 500 us, p99 = 990 us.
  for (int64_t us = 1; us <= 1000; ++us) h.record(us * 1000);
  EXPECT_TRUE(within_one_bucket(h.percentile_ns(0.50), 500'000));
  EXPECT_TRUE(within_one_bucket(h.percentile_ns(0.99), 990'000));
  EXPECT_EQ(h.max_ns(), 1'000'000);
  EXPECT_EQ(h.percentile_ns(1.0), 1'000'000);  // capped at the exact max
  EXPECT_EQ(h.percentile_ns(std::numeric_limits<double>::quiet_NaN()), 1'000'000);
  EXPECT_EQ(h.percentile_ns(-3.0), h.percentile_ns(0.0));
}

TEST(LatencyHistogram, OutlierOnlyMovesTheTop) {
  H h;
  for (int i = 0; i < 999; ++i) h.record(20'000);
  h.record(3'900'000);  // the VM's typical multi-ms outlier
  EXPECT_TRUE(within_one_bucket(h.percentile_ns(0.99), 20'000));
  EXPECT_EQ(h.max_ns(), 3'900'000);
}

// Merged overflow samples have unknown values: they must not invent a maximum or a mean beyond
// the file's range (the true extremes come separately).
TEST(LatencyHistogram, MergedOverflowCountsAtTheRangeEdgeWithoutInventingAMaximum) {
  H h;
  h.add_bin_count(2, 1);
  h.add_overflow(3, 10'000);  // a 10-bin file's overflows
  EXPECT_EQ(h.count(), 4u);
  EXPECT_EQ(h.overflow(), 3u);
  EXPECT_EQ(h.max_ns(), 2'500) << "the overflow's values are unknown: no invented maximum";
  EXPECT_DOUBLE_EQ(h.mean_ns(), (2'500.0 + 3 * 10'000.0) / 4);
  h.note_extremes(2'100, 37'000);
  EXPECT_EQ(h.max_ns(), 37'000);
  EXPECT_EQ(h.percentile_ns(0.99), 37'000);
  EXPECT_LE(h.percentile_ns(0.25), 3'000) << "the 1 us bin's sample reports at most its upper edge";
}

TEST(LatencyHistogram, MergeAddsEverySample) {
  H a, b;
  for (int i = 0; i < 100; ++i) a.record(1'000 + i);
  for (int i = 0; i < 50; ++i) b.record(-10 + i * 100'000);
  b.add_overflow(2, 10'000'000);
  a.merge(b);
  EXPECT_EQ(a.count(), 152u);
  EXPECT_EQ(a.overflow(), 2u);
  EXPECT_EQ(a.negative(), 1u);
  EXPECT_EQ(a.min_ns(), -10);
  EXPECT_EQ(a.max_ns(), -10 + 49 * 100'000);
  EXPECT_EQ(a.percentile_ns(1.0), a.max_ns());
}

// Fuzzing finding: huge merged counts overflowed signed arithmetic (UB). Counts saturate now;
// the UBSan build runs this too.
TEST(LatencyHistogram, HugeMergedCountsSaturateInsteadOfWrapping) {
  constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
  H h;
  h.add_bin_count(5, kMax);
  h.add_bin_count(5, kMax);
  h.add_bin_count(kMax, 3);  // a bin beyond any duration: the top bucket
  h.add_overflow(kMax, std::numeric_limits<int64_t>::max());
  EXPECT_EQ(h.count(), kMax);
  EXPECT_EQ(h.overflow(), kMax);
  EXPECT_EQ(h.bucket(H::bucket_of(5'999)), kMax);
  EXPECT_EQ(h.bucket(H::kBucketCount - 1), 3u);
  EXPECT_GT(h.mean_ns(), 0.0);
  EXPECT_GT(h.percentile_ns(0.5), 0);
}

TEST(LatencyHistogram, BucketsCoverTheWholeInt64RangeContiguously) {
  const int64_t top = std::numeric_limits<int64_t>::max();
  EXPECT_EQ(H::bucket_of(top), H::kBucketCount - 1);
  EXPECT_EQ(H::bucket_upper_ns(H::kBucketCount - 1), top);
  EXPECT_EQ(H::bucket_lower_ns(0), 0);
  for (std::size_t b = 0; b + 1 < H::kBucketCount; ++b) {
    const int64_t lower = H::bucket_lower_ns(b), upper = H::bucket_upper_ns(b);
    ASSERT_EQ(H::bucket_lower_ns(b + 1), upper + 1) << b;
    if (lower > upper) continue;  // a unit bucket below 250 ns that holds no whole ns
    ASSERT_EQ(H::bucket_of(lower), b) << b;
    ASSERT_EQ(H::bucket_of(upper), b) << b;
    ASSERT_GT(H::bucket_of(upper + 1), b) << b;
  }
  H h;
  h.record(top);
  EXPECT_EQ(h.percentile_ns(0.5), top);
}

// The property the cyclictest files rely on: a bucket never straddles a whole microsecond, and
// below 128 us none is wider than 1 us. Above 250 ns a bucket is at most 1/128 of its values wide.
TEST(LatencyHistogram, BucketsAreMicrosecondAlignedAndAtMostOneOver128Wide) {
  for (std::size_t b = 0; b < H::kBucketCount; ++b) {
    const int64_t lower = H::bucket_lower_ns(b), upper = H::bucket_upper_ns(b);
    if (lower > upper) continue;
    const bool inside_one_us = lower / 1000 == upper / 1000;
    const bool whole_us = lower % 1000 == 0 &&
                          (upper == std::numeric_limits<int64_t>::max() || (upper + 1) % 1000 == 0);
    ASSERT_TRUE(inside_one_us || whole_us)
        << "bucket " << b << " [" << lower << ", " << upper << "]";
    if (upper < 128'000) {
      ASSERT_TRUE(inside_one_us) << b;
    }
    if (lower >= 250) {
      ASSERT_LE(upper - lower, lower / 128) << b;
    }
  }
}

TEST(LatencyHistogram, SizeOfOneInstance) {
  // RigLoop holds about a dozen of these in locked memory.
  EXPECT_LE(sizeof(H), 60u * 1024u);
  EXPECT_EQ(H::kBucketCount, 7300u);
}

TEST(LatencyHistogram, RecordDoesNotAllocate) {
  auto h = std::make_unique<H>();
  hil::test::reset_counted_allocations();
  hil::test::start_counting_this_thread();
  for (int64_t v = 0; v < 100'000'000; v += 9973) h->record(v);
  h->reset();
  h->record(5);
  hil::test::stop_counting_this_thread();
  EXPECT_EQ(hil::test::counted_allocations(), 0u);
  EXPECT_EQ(h->count(), 1u);
}

}  // namespace
}  // namespace hil::rt
