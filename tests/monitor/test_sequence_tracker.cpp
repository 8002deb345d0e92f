#include "hil/monitor/sequence_tracker.hpp"

#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"

namespace hil::monitor {
namespace {

using Arrival = SequenceTracker::Arrival;
constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();

TEST(SequenceTracker, StartsEmpty) {
  SequenceTracker t;
  EXPECT_TRUE(t.empty());
  EXPECT_EQ(t.received(), 0u);
  EXPECT_EQ(t.gap_events(), 0u);
  EXPECT_EQ(t.missing(), 0u);
}

TEST(SequenceTracker, ContiguousRunHasNoGaps) {
  SequenceTracker t;
  EXPECT_EQ(t.observe(0), Arrival::kFirst);
  for (uint64_t s = 1; s < 5000; ++s) ASSERT_EQ(t.observe(s), Arrival::kNext) << s;
  EXPECT_EQ(t.received(), 5000u);
  EXPECT_EQ(t.first_seq(), 0u);
  EXPECT_EQ(t.highest_seq(), 4999u);
  EXPECT_EQ(t.gap_events(), 0u);
  EXPECT_EQ(t.missing(), 0u);
  EXPECT_EQ(t.duplicates(), 0u);
  EXPECT_EQ(t.late(), 0u);
}

TEST(SequenceTracker, FirstSampleNeedNotBeZero) {
  SequenceTracker t;
  EXPECT_EQ(t.observe(1000), Arrival::kFirst);
  EXPECT_EQ(t.observe(1001), Arrival::kNext);
  EXPECT_EQ(t.first_seq(), 1000u);
  EXPECT_EQ(t.missing(), 0u);  // numbers before the first are not "missing"
}

TEST(SequenceTracker, CountsGapEventsAndMissingSamples) {
  SequenceTracker t;
  t.observe(0);
  t.observe(1);
  EXPECT_EQ(t.observe(5), Arrival::kAfterGap);  // 2, 3, 4 missing
  EXPECT_EQ(t.observe(6), Arrival::kNext);
  EXPECT_EQ(t.observe(8), Arrival::kAfterGap);  // 7 missing
  EXPECT_EQ(t.gap_events(), 2u);
  EXPECT_EQ(t.missing(), 4u);
  EXPECT_EQ(t.highest_seq(), 8u);
  EXPECT_EQ(t.received(), 5u);
}

TEST(SequenceTracker, DuplicateOfLatestAndOfOlder) {
  SequenceTracker t;
  t.observe(0);
  t.observe(1);
  t.observe(2);
  EXPECT_EQ(t.observe(2), Arrival::kDuplicate);
  EXPECT_EQ(t.observe(0), Arrival::kDuplicate);
  EXPECT_EQ(t.duplicates(), 2u);
  EXPECT_EQ(t.late(), 0u);
  EXPECT_EQ(t.gap_events(), 0u);
  EXPECT_EQ(t.received(), 5u);
}

TEST(SequenceTracker, LateArrivalFillsGapAndItsRepeatIsDuplicate) {
  SequenceTracker t;
  t.observe(0);
  t.observe(3);  // 1, 2 missing
  EXPECT_EQ(t.missing(), 2u);
  EXPECT_EQ(t.observe(2), Arrival::kLate);
  EXPECT_EQ(t.missing(), 1u);
  EXPECT_EQ(t.observe(2), Arrival::kDuplicate);
  EXPECT_EQ(t.observe(1), Arrival::kLate);
  EXPECT_EQ(t.missing(), 0u);
  EXPECT_EQ(t.late(), 2u);
  EXPECT_EQ(t.duplicates(), 1u);
  EXPECT_EQ(t.gap_events(), 1u);  // the event stays counted
}

TEST(SequenceTracker, LateBelowFirstDoesNotReduceMissing) {
  SequenceTracker t;
  t.observe(10);
  t.observe(12);  // 11 missing
  EXPECT_EQ(t.observe(9), Arrival::kLate);
  EXPECT_EQ(t.missing(), 1u);
  EXPECT_EQ(t.observe(9), Arrival::kDuplicate);
}

TEST(SequenceTracker, SlotsReusedAfterWindowAdvanceAreNotStaleDuplicates) {
  SequenceTracker t;
  t.observe(0);
  // 0 and kWindow share a ring slot; after a gap over kWindow - 1 numbers the slot of the skipped
  // ones must read "not seen".
  t.observe(SequenceTracker::kWindow + 5);
  EXPECT_EQ(t.observe(SequenceTracker::kWindow), Arrival::kLate);
  EXPECT_EQ(t.observe(7), Arrival::kLate);
  EXPECT_EQ(t.missing(), SequenceTracker::kWindow + 4 - 2);

  // The same with steps shorter than the window: 0's slot is cleared when 1024 is stepped over.
  SequenceTracker u;
  u.observe(0);
  u.observe(1000);
  u.observe(1030);
  EXPECT_EQ(u.observe(SequenceTracker::kWindow), Arrival::kLate);
  EXPECT_EQ(u.observe(SequenceTracker::kWindow), Arrival::kDuplicate);
}

TEST(SequenceTracker, TooOldToClassifyCountsLateWithoutChangingMissing) {
  SequenceTracker t;
  t.observe(0);
  t.observe(2);  // 1 missing
  for (uint64_t s = 3; s < 3 + 2 * SequenceTracker::kWindow; ++s) t.observe(s);
  EXPECT_EQ(t.observe(1), Arrival::kLate);
  EXPECT_EQ(t.observe(0), Arrival::kLate);  // a duplicate, but beyond the window
  EXPECT_EQ(t.missing(), 1u);
  EXPECT_EQ(t.late(), 2u);
}

TEST(SequenceTracker, SixtyFourBitNumbersNearTheTopAreWrapFree) {
  SequenceTracker t;
  EXPECT_EQ(t.observe(kMax - 2), Arrival::kFirst);
  EXPECT_EQ(t.observe(kMax - 1), Arrival::kNext);
  EXPECT_EQ(t.observe(kMax), Arrival::kNext);
  EXPECT_EQ(t.gap_events(), 0u);
  // 0 after UINT64_MAX is not "next" (no wrap): it is an old number.
  EXPECT_EQ(t.observe(0), Arrival::kLate);
  EXPECT_EQ(t.observe(kMax), Arrival::kDuplicate);
  EXPECT_EQ(t.highest_seq(), kMax);
}

TEST(SequenceTracker, HugeGapIsCountedExactly) {
  SequenceTracker t;
  t.observe(0);
  EXPECT_EQ(t.observe(kMax), Arrival::kAfterGap);
  EXPECT_EQ(t.gap_events(), 1u);
  EXPECT_EQ(t.missing(), kMax - 1);
  // Above 2^32: the count does not truncate to 32 bits.
  SequenceTracker u;
  u.observe(uint64_t{1} << 40);
  u.observe((uint64_t{1} << 41) + 1);
  EXPECT_EQ(u.missing(), uint64_t{1} << 40);
}

TEST(SequenceTracker, ObserveDoesNotAllocate) {
  SequenceTracker t;
  hil::test::reset_counted_allocations();
  hil::test::start_counting_this_thread();
  for (uint64_t s = 0; s < 10000; s += 1 + s % 3) t.observe(s);
  t.observe(5);
  hil::test::stop_counting_this_thread();
  EXPECT_EQ(hil::test::counted_allocations(), 0u);
  EXPECT_GT(t.gap_events(), 0u);
}

}  // namespace
}  // namespace hil::monitor
