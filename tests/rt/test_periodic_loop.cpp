#include <gtest/gtest.h>

#include <atomic>
#include <memory>

#include "hil/rt/clock.hpp"
#include "hil/rt/periodic_loop.hpp"

namespace {

using hil::rt::CycleInfo;
using hil::rt::LoopConfig;
using hil::rt::LoopStats;
using hil::rt::OverrunPolicy;
using hil::rt::PeriodicLoop;

constexpr int64_t kPeriod = 100'000;
constexpr int64_t kStart = 1'000'000;

// Drives schedule_next with a fake clock: each cycle starts at max(deadline, previous end) and
// takes the given execution time. Returns the start times of the cycles.
struct FakeClockLoop {
  LoopConfig cfg;
  std::unique_ptr<LoopStats> stats = std::make_unique<LoopStats>();
  int64_t deadline = kStart;
  int64_t now = kStart;
  std::vector<int64_t> deadlines;
  void cycle(int64_t exec_ns) {
    now = std::max(now, deadline);
    deadlines.push_back(deadline);
    now += exec_ns;
    deadline = PeriodicLoop::schedule_next(cfg, deadline, now, *stats);
  }
};

TEST(PeriodicLoopOverrun, OnTimeCyclesAdvanceOnePeriod) {
  FakeClockLoop loop;
  loop.cfg.period_ns = kPeriod;
  for (int i = 0; i < 10; ++i) loop.cycle(10'000);
  EXPECT_EQ(loop.deadline, kStart + 10 * kPeriod);
  EXPECT_EQ(loop.stats->overruns, 0u);
}

TEST(PeriodicLoopOverrun, TaskOfOneAndAHalfPeriodsUnderSkipKeepsPhase) {
  FakeClockLoop loop;
  loop.cfg.period_ns = kPeriod;
  loop.cfg.overrun_policy = OverrunPolicy::kSkip;
  loop.cycle(10'000);
  loop.cycle(kPeriod * 3 / 2);  // the slow one, released at start + 1 period
  EXPECT_EQ(loop.stats->overruns, 1u);
  EXPECT_EQ(loop.stats->skipped_periods, 1u);
  for (int i = 0; i < 5; ++i) loop.cycle(10'000);
  // The release at start + 2 periods was dropped; every deadline stays on the grid.
  const std::vector<int64_t> expected{kStart,
                                      kStart + kPeriod,
                                      kStart + 3 * kPeriod,
                                      kStart + 4 * kPeriod,
                                      kStart + 5 * kPeriod,
                                      kStart + 6 * kPeriod,
                                      kStart + 7 * kPeriod};
  EXPECT_EQ(loop.deadlines, expected);
  EXPECT_EQ(loop.stats->overruns, 1u);
}

TEST(PeriodicLoopOverrun, TaskOfOneAndAHalfPeriodsUnderCatchUpRecovers) {
  FakeClockLoop loop;
  loop.cfg.period_ns = kPeriod;
  loop.cfg.overrun_policy = OverrunPolicy::kCatchUp;
  loop.cycle(10'000);
  loop.cycle(kPeriod * 3 / 2);
  const int64_t end_of_slow = loop.now;
  loop.cycle(10'000);  // the missed release runs at once, late
  EXPECT_EQ(loop.deadlines[2], kStart + 2 * kPeriod);
  EXPECT_EQ(end_of_slow, kStart + kPeriod * 5 / 2);
  for (int i = 0; i < 5; ++i) loop.cycle(10'000);
  // No release lost, on the grid, and back on time (the last cycle started at its deadline).
  EXPECT_EQ(loop.stats->overruns, 1u);
  EXPECT_EQ(loop.stats->skipped_periods, 0u);
  for (std::size_t i = 0; i < loop.deadlines.size(); ++i) {
    EXPECT_EQ(loop.deadlines[i], kStart + static_cast<int64_t>(i) * kPeriod);
  }
  EXPECT_EQ(loop.deadline, kStart + 8 * kPeriod);
}

TEST(PeriodicLoopOverrun, CatchUpBacklogIsBounded) {
  FakeClockLoop loop;
  loop.cfg.period_ns = kPeriod;
  loop.cfg.overrun_policy = OverrunPolicy::kCatchUp;
  loop.cfg.max_catch_up_periods = 5;
  loop.cycle(20 * kPeriod + 10);  // a 20-period stall
  EXPECT_EQ(loop.stats->overruns, 1u);
  EXPECT_EQ(loop.stats->skipped_periods, 15u);
  EXPECT_EQ(loop.deadline, kStart + 16 * kPeriod);  // 5 late releases still to run: 16..20
}

// A real run: one cycle busy-waits 1.5 periods; the loop counts it and keeps going.
class SlowOnceTask : public hil::rt::CyclicTask {
 public:
  void on_cycle(const CycleInfo& info) noexcept override {
    if (info.cycle == 20) {
      const int64_t until = hil::rt::monotonic_ns() + 3 * period_ns / 2;
      while (hil::rt::monotonic_ns() < until) {
      }
    }
    if (info.cycle > 0) {
      // Deadlines advance by whole periods: the phase is kept whatever happened.
      if ((info.deadline_ns - first_deadline) % period_ns != 0) off_grid.fetch_add(1);
    } else {
      first_deadline = info.deadline_ns;
    }
    cycles.fetch_add(1);
  }
  int64_t period_ns = 1'000'000;
  int64_t first_deadline = 0;
  std::atomic<uint64_t> cycles{0};
  std::atomic<uint64_t> off_grid{0};
};

TEST(PeriodicLoop, RealRunCountsAnInjectedOverrun) {
  SlowOnceTask task;
  LoopConfig cfg;
  cfg.period_ns = task.period_ns;  // 1 kHz: wide margins on a shared VM
  cfg.overrun_policy = OverrunPolicy::kCatchUp;
  cfg.thread.policy = hil::rt::SchedPolicy::kOther;
  cfg.thread.lock_memory = false;
  auto loop = std::make_unique<PeriodicLoop>(cfg, task);
  loop->start();
  while (task.cycles.load() < 60) hil::rt::sleep_until_ns(hil::rt::monotonic_ns() + 1'000'000);
  loop->stop();
  EXPECT_GE(loop->stats().overruns, 1u);
  EXPECT_EQ(task.off_grid.load(), 0u);
  EXPECT_EQ(loop->stats().cycles, task.cycles.load());
}

// The command lines' spellings and the reports' names are one table: each name maps to its
// policy and back, and there is a name for every policy.
TEST(PeriodicLoop, OverrunPolicyNamesRoundTrip) {
  const auto& names = hil::rt::overrun_policy_names();
  ASSERT_EQ(names.size(), 2u);
  for (const auto& [name, policy] : names) EXPECT_EQ(name, hil::rt::to_string(policy));
  EXPECT_EQ(names.at("skip"), OverrunPolicy::kSkip);
  EXPECT_EQ(names.at("catch-up"), OverrunPolicy::kCatchUp);
}

}  // namespace
