#include <gtest/gtest.h>

#include <memory>

#include "hil/rt/rt_log.hpp"
#include "hil/rt/rt_log_drain.hpp"

namespace {

using hil::rt::LogLevel;

TEST(RtLog, RecordsCarryNumbersAndAreFormattedOffTheLoop) {
  auto log = std::make_unique<hil::rt::RtLog>();
  ASSERT_TRUE(
      log->log(LogLevel::kWarn, "overrun {} took {:.1f} us on cpu {}", uint64_t{7}, 123.45, -1));
  hil::rt::LogRecord r;
  ASSERT_TRUE(log->queue().try_pop(r));
  EXPECT_EQ(r.level, LogLevel::kWarn);
  EXPECT_EQ(r.arg_count, 3);
  EXPECT_GT(r.time_ns, 0);
  EXPECT_EQ(hil::rt::RtLogDrain::format(r), "overrun 7 took 123.5 us on cpu -1");
}

TEST(RtLog, AFullQueueDropsAndCountsInsteadOfBlocking) {
  auto log = std::make_unique<hil::rt::RtLog>();
  const std::size_t capacity = hil::rt::RtLog::Queue::capacity();
  for (std::size_t i = 0; i < capacity; ++i) ASSERT_TRUE(log->log(LogLevel::kInfo, "n {}", i));
  EXPECT_FALSE(log->log(LogLevel::kInfo, "n {}", 0));
  EXPECT_FALSE(log->log(LogLevel::kInfo, "n {}", 1));
  EXPECT_EQ(log->drops(), 2u);
}

TEST(RtLog, BadFormatIsReportedNotThrown) {
  hil::rt::LogRecord r;
  r.format = "needs {} {}";
  r.arg_count = 1;
  r.args[0] = hil::rt::LogArg::of(1);
  EXPECT_NE(hil::rt::RtLogDrain::format(r).find("bad log format"), std::string::npos);
}

TEST(RtLogDrain, RepeatsOfOneMessageAreRateLimited) {
  auto log = std::make_unique<hil::rt::RtLog>();
  hil::rt::RtLogDrain drain(*log, /*burst=*/3, /*window_s=*/60.0);
  for (int i = 0; i < 100; ++i) log->log(LogLevel::kWarn, "same message {}", i);
  log->log(LogLevel::kInfo, "another message");
  EXPECT_EQ(drain.drain(), 101u);
  EXPECT_EQ(drain.printed(), 4u);  // 3 of the repeated one + the other
  EXPECT_EQ(drain.suppressed(), 97u);
  drain.flush();  // prints the "repeated 97 more times" summary
}

}  // namespace
