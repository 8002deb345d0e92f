// RigEventLog: bounded memory for any number of events; the report keeps the first and the last
// ones and the count per kind of all of them.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "hil/rig/event_log.hpp"

using hil::rig::RigEvent;
using hil::rig::RigEventKind;
using hil::rig::RigEventLog;

namespace {

RigEvent event(uint64_t n) {
  return RigEvent{n % 2 == 0 ? RigEventKind::kDutSilent : RigEventKind::kDutBack,
                  static_cast<int64_t>(n), static_cast<double>(n), 0};
}

}  // namespace

TEST(RigEventLog, KeepsEverythingWhileShort) {
  RigEventLog log;
  for (uint64_t n = 0; n < 10; ++n) log.add(event(n));
  const auto kept = log.kept();
  ASSERT_EQ(kept.size(), 10u);
  for (uint64_t n = 0; n < 10; ++n) EXPECT_EQ(kept[n].time_ns, static_cast<int64_t>(n));
  EXPECT_EQ(log.total(), 10u);
  EXPECT_EQ(log.dropped(), 0u);
  EXPECT_EQ(log.count(RigEventKind::kDutSilent), 5u);
  EXPECT_EQ(log.count(RigEventKind::kDutBack), 5u);
}

TEST(RigEventLog, KeepsTheFirstAndTheLastAndCountsAllWithoutAllocating) {
  RigEventLog log;
  constexpr uint64_t kTotal = 100'003;
  hil::test::reset_counted_allocations();
  hil::test::start_counting_this_thread();
  for (uint64_t n = 0; n < kTotal; ++n) log.add(event(n));
  hil::test::stop_counting_this_thread();
  EXPECT_EQ(hil::test::counted_allocations(), 0u);
  const auto kept = log.kept();
  constexpr std::size_t k = RigEventLog::kKeep;
  ASSERT_EQ(kept.size(), 2 * k);
  for (std::size_t i = 0; i < k; ++i) {
    EXPECT_EQ(kept[i].time_ns, static_cast<int64_t>(i));
    EXPECT_EQ(kept[k + i].time_ns, static_cast<int64_t>(kTotal - k + i));
  }
  EXPECT_EQ(log.total(), kTotal);
  EXPECT_EQ(log.dropped(), kTotal - 2 * k);
  EXPECT_EQ(log.count(RigEventKind::kDutSilent), (kTotal + 1) / 2);
  EXPECT_EQ(log.count(RigEventKind::kDutBack), kTotal / 2);
  EXPECT_EQ(log.count(RigEventKind::kLinkDown), 0u);
}

TEST(RigEventLog, PartlyFilledRingKeepsOrder) {
  RigEventLog log;
  constexpr uint64_t kTotal = RigEventLog::kKeep + 5;
  for (uint64_t n = 0; n < kTotal; ++n) log.add(event(n));
  const auto kept = log.kept();
  ASSERT_EQ(kept.size(), kTotal);
  for (uint64_t n = 0; n < kTotal; ++n) EXPECT_EQ(kept[n].time_ns, static_cast<int64_t>(n));
  EXPECT_EQ(log.dropped(), 0u);
}

// The two 32-bit halves of an event value survive the round trip, and describe() prints them
// where the wording says (uptimes in s from ms; the port-table hash in hex).
TEST(RigEventDescribe, PrintsBothHalvesOfAPackedValue) {
  using hil::rig::describe;
  using hil::rig::pack_value;
  EXPECT_EQ(hil::rig::unpack_value(pack_value(0xffffffffu, 7)).hi, 0xffffffffu);
  EXPECT_EQ(hil::rig::unpack_value(pack_value(0xffffffffu, 7)).lo, 7u);
  const std::string restarted =
      describe({RigEventKind::kDutRestarted, 0, 1.0, pack_value(5000, 40)});
  EXPECT_NE(restarted.find("from 5.000 s (expected) to 0.040 s"), std::string::npos) << restarted;
  const std::string second = describe({RigEventKind::kDutSecondPeer, 0, 1.0, pack_value(900, 83)});
  EXPECT_NE(second.find("at 0.900 s and 0.083 s"), std::string::npos) << second;
  const std::string wrong =
      describe({RigEventKind::kDutWrongPlant, 0, 1.0, pack_value(2, 0xdeadbeefu)});
  EXPECT_NE(wrong.find("plant id 2 with port table 0xdeadbeef"), std::string::npos) << wrong;
}
