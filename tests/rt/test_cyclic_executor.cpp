#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "fake_clock.hpp"
#include "hil/rt/clock.hpp"
#include "hil/rt/cyclic_executor.hpp"
#include "hil/rt/cyclictest_format.hpp"
#include "hil/rt/timing_summary.hpp"

namespace {

using hil::rt::CycleInfo;
using hil::rt::CyclicExecutor;
using hil::rt::TaskFn;

struct Recorder {
  std::vector<uint64_t> fast, slow;
  int64_t slow_busy_ns = 0;
  void on_fast(const CycleInfo& i) noexcept { fast.push_back(i.period_index); }
  void on_slow(const CycleInfo& i) noexcept {
    slow.push_back(i.period_index);
    const int64_t until = hil::rt::monotonic_ns() + slow_busy_ns;
    while (hil::rt::monotonic_ns() < until) {
    }
  }
};

CycleInfo cycle_at(uint64_t k) {
  CycleInfo c;
  c.cycle = k;
  c.period_index = k;
  c.woke_ns = hil::rt::monotonic_ns();
  c.deadline_ns = c.woke_ns;
  return c;
}

// Base periods are long here on purpose: overruns are judged on the real clock, and a shared or
// sanitizer-slowed machine stalls for far more than 100 us; only the slow task's busy wait may
// cause one.
TEST(CyclicExecutor, TasksRunAtTheirOwnRatesAndPhases) {
  Recorder rec;
  auto ex = std::make_unique<CyclicExecutor>(100'000'000);
  ex->add({"fast", 1, 0}, TaskFn::bind<&Recorder::on_fast>(&rec));
  ex->add({"slow", 10, 3}, TaskFn::bind<&Recorder::on_slow>(&rec));
  for (uint64_t k = 0; k < 40; ++k) ex->on_cycle(cycle_at(k));
  EXPECT_EQ(rec.fast.size(), 40u);
  EXPECT_EQ(rec.slow, (std::vector<uint64_t>{3, 13, 23, 33}));
  EXPECT_EQ(ex->task_stats(1).runs, 4u);
  EXPECT_EQ(ex->task_stats(0).overruns, 0u);
}

TEST(CyclicExecutor, ATaskSlowerThanItsOwnPeriodCountsOverrunsPerTask) {
  Recorder rec;
  rec.slow_busy_ns = 300'000'000;  // 300 ms for a task with a 200 ms period (10 x 20 ms)
  auto ex = std::make_unique<CyclicExecutor>(20'000'000);
  ex->add({"fast", 1, 0}, TaskFn::bind<&Recorder::on_fast>(&rec));
  ex->add({"slow", 10, 0}, TaskFn::bind<&Recorder::on_slow>(&rec));
  for (uint64_t k = 0; k < 20; ++k) ex->on_cycle(cycle_at(k));
  EXPECT_EQ(ex->task_stats(1).overruns, 2u);
  EXPECT_EQ(ex->task_stats(0).overruns, 0u);  // the fast task itself finished in time
  // 300 ms is beyond the 10 ms histogram file
  EXPECT_EQ(hil::rt::histogram_column(ex->task_stats(1).exec_time).overflow, 2u);
}

TEST(CyclicExecutor, RejectsBadTaskDeclarations) {
  Recorder rec;
  CyclicExecutor ex(100'000);
  EXPECT_THROW(ex.add({"x", 0, 0}, TaskFn::bind<&Recorder::on_fast>(&rec)), std::invalid_argument);
  EXPECT_THROW(ex.add({"x", 4, 4}, TaskFn::bind<&Recorder::on_fast>(&rec)), std::invalid_argument);
  for (std::size_t i = 0; i < CyclicExecutor::kMaxTasks; ++i) {
    ex.add({"x", 1, 0}, TaskFn::bind<&Recorder::on_fast>(&rec));
  }
  EXPECT_THROW(ex.add({"x", 1, 0}, TaskFn::bind<&Recorder::on_fast>(&rec)), std::invalid_argument);
}

TEST(TimingSummary, OnePassPercentilesMatchTheHistogram) {
  auto h = std::make_unique<hil::rt::LatencyHistogram>();
  for (int i = 0; i < 100'000; ++i) h->record((i % 100) * 1000 + 10);  // 0..99 us uniform
  h->record(5'000'000);                                                // one outlier
  const auto s = hil::rt::summarize(*h);
  EXPECT_EQ(s.count, 100'001u);
  EXPECT_EQ(s.p50_ns, h->percentile_ns(0.5));
  EXPECT_EQ(s.p99_ns, h->percentile_ns(0.99));
  EXPECT_EQ(s.p999_ns, h->percentile_ns(0.999));
  EXPECT_EQ(s.p9999_ns, h->percentile_ns(0.9999));
  EXPECT_EQ(s.max_ns, 5'000'000);
  // The 50000.5th of 100001 samples is 50.01 us: its bucket's upper bound, <= 1/128 above.
  EXPECT_GE(s.p50_ns, 50'010);
  EXPECT_LE(s.p50_ns, 50'010 + 50'010 / 128);
}

}  // namespace

namespace {

// On a fake clock the execution times, periods and overruns are exact: a task that takes 30 us of
// fake time per run, every second base period of 100 us, overruns only when it takes longer than
// its own period (200 us).
struct FakeBusyTask {
  hil::test::FakeClock* clock;
  int64_t busy_ns;
  void run(const CycleInfo&) noexcept { clock->advance_ns(busy_ns); }
};

TEST(CyclicExecutor, ExecutionTimesComeFromTheInjectedClock) {
  hil::test::FakeClock clock(1'000'000);
  CyclicExecutor ex(100'000, clock.clock());
  FakeBusyTask task{&clock, 30'000};
  ex.add({"busy", 2, 0}, TaskFn::bind<&FakeBusyTask::run>(&task));
  for (uint64_t k = 0; k < 10; ++k) {
    clock.set_ns(1'000'000 + static_cast<int64_t>(k) * 100'000);
    CycleInfo c;
    c.cycle = k;
    c.period_index = k;
    c.woke_ns = clock.now_ns();
    c.deadline_ns = c.woke_ns;
    if (k == 6) task.busy_ns = 250'000;  // longer than its 200 us period: one overrun
    ex.on_cycle(c);
    task.busy_ns = 30'000;
  }
  const auto& st = ex.task_stats(0);
  EXPECT_EQ(st.runs, 5u);
  EXPECT_EQ(st.overruns, 1u);
  EXPECT_EQ(st.exec_time.max_ns(), 250'000);
  EXPECT_EQ(st.exec_time.min_ns(), 30'000);
  EXPECT_EQ(st.period_min_ns, 200'000);
  EXPECT_EQ(st.period_max_ns, 200'000);
  EXPECT_GT(clock.reads(), 0u);
}

}  // namespace
