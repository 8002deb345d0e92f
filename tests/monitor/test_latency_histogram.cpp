#include "hil/monitor/latency_histogram.hpp"

#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"

namespace hil::monitor {
namespace {

TEST(MonitorLatencyHistogram, EmptyReportsZero) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile(0.5), 0);
  EXPECT_EQ(h.max(), 0);
}

TEST(MonitorLatencyHistogram, SmallValuesAreExact) {
  LatencyHistogram h;
  for (int64_t v = 1; v <= 60; ++v) h.add(v);
  EXPECT_EQ(h.percentile(0.5), 30);
  EXPECT_EQ(h.percentile(1.0), 60);
  EXPECT_EQ(h.percentile(0.0), 1);
  EXPECT_EQ(h.min(), 1);
  EXPECT_EQ(h.max(), 60);
}

TEST(MonitorLatencyHistogram, PercentilesWithinBucketResolution) {
  LatencyHistogram h;
  // 1 us .. 1000 us in 1 us steps: p50 = 500 us, p99 = 990 us.
  for (int64_t us = 1; us <= 1000; ++us) h.add(us * 1000);
  const auto near = [](int64_t got, int64_t want) {
    return got >= want && got <= want + want / 32 + 1;  // upper bucket edge, <= 1/32 above
  };
  EXPECT_PRED2(near, h.percentile(0.50), 500'000);
  EXPECT_PRED2(near, h.percentile(0.99), 990'000);
  EXPECT_EQ(h.max(), 1'000'000);
  EXPECT_EQ(h.percentile(1.0), 1'000'000);  // capped at the exact max
}

TEST(MonitorLatencyHistogram, OutlierOnlyMovesTheTop) {
  LatencyHistogram h;
  for (int i = 0; i < 999; ++i) h.add(20'000);
  h.add(3'900'000);  // the VM's typical multi-ms outlier
  EXPECT_LE(h.percentile(0.99), 20'000 + 20'000 / 32 + 1);
  EXPECT_EQ(h.max(), 3'900'000);
}

TEST(MonitorLatencyHistogram, NegativeValuesCountedSeparately) {
  LatencyHistogram h;
  h.add(-5);
  h.add(10);
  EXPECT_EQ(h.negative(), 1u);
  EXPECT_EQ(h.min(), 0);
  EXPECT_EQ(h.count(), 2u);
}

TEST(MonitorLatencyHistogram, BucketsCoverTheWholeInt64Range) {
  const int64_t top = std::numeric_limits<int64_t>::max();
  EXPECT_EQ(LatencyHistogram::bucket_of(top), LatencyHistogram::kBucketCount - 1);
  EXPECT_EQ(LatencyHistogram::bucket_upper_bound(LatencyHistogram::kBucketCount - 1), top);
  // Each bucket's upper bound maps back to the bucket, and the next value to the next bucket.
  for (std::size_t b = 0; b + 1 < LatencyHistogram::kBucketCount; ++b) {
    const int64_t upper = LatencyHistogram::bucket_upper_bound(b);
    ASSERT_EQ(LatencyHistogram::bucket_of(upper), b);
    ASSERT_EQ(LatencyHistogram::bucket_of(upper + 1), b + 1);
  }
  LatencyHistogram h;
  h.add(top);
  EXPECT_EQ(h.percentile(0.5), top);
}

TEST(MonitorLatencyHistogram, AddDoesNotAllocate) {
  LatencyHistogram h;
  hil::test::reset_counted_allocations();
  hil::test::start_counting_this_thread();
  for (int64_t v = 0; v < 100'000'000; v += 9973) h.add(v);
  hil::test::stop_counting_this_thread();
  EXPECT_EQ(hil::test::counted_allocations(), 0u);
  EXPECT_GT(h.count(), 0u);
}

}  // namespace
}  // namespace hil::monitor
