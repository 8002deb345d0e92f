#pragma once
// One periodic real-time thread: absolute-time sleeps on CLOCK_MONOTONIC (no drift), wake-up
// latency and execution time measured every cycle, overruns detected and handled by policy.
#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <thread>

#include "hil/rt/latency_histogram.hpp"
#include "hil/rt/thread_config.hpp"

namespace hil::rt {

// A cycle overruns when it ends after the next period has begun (a slow task, or a wake-up so
// late that the period was already over). What to do with the releases it overlapped:
enum class OverrunPolicy {
  kSkip,     // drop them: the next cycle waits for the first release still in the future
  kCatchUp,  // run them back to back, late, until the loop is back on schedule (bounded)
};
// Both keep the phase: deadlines always stay on the grid start + k * period.

// The policies' names on command lines and in reports ("skip", "catch-up"): one table, so every
// option that sets a policy accepts and prints the same spellings.
const char* to_string(OverrunPolicy policy) noexcept;
const std::map<std::string, OverrunPolicy>& overrun_policy_names();

struct CycleInfo {
  uint64_t cycle = 0;         // index of this cycle (cycles actually run)
  uint64_t period_index = 0;  // index of its release on the grid (jumps over skipped periods)
  int64_t deadline_ns = 0;    // when this cycle was due (its release time)
  int64_t woke_ns = 0;        // when the thread actually started it
  int64_t latency_ns = 0;     // woke - deadline
};

class CyclicTask {
 public:
  virtual ~CyclicTask() = default;
  // Runs on the loop thread once it is configured, before the first cycle: may allocate.
  virtual void on_start() {}
  // RT-safe: called once per cycle.
  virtual void on_cycle(const CycleInfo& info) noexcept = 0;
  // Runs on the loop thread after its last cycle.
  virtual void on_stop() {}
};

struct LoopConfig {
  int64_t period_ns = 100'000;
  OverrunPolicy overrun_policy = OverrunPolicy::kCatchUp;
  uint64_t max_catch_up_periods =
      100;  // backlog bound after a long stall; older releases are skipped
  ThreadConfig thread;
};

// Loop statistics; written only by the loop thread, read by others after stop() or via the
// telemetry the task publishes.
struct LoopStats {
  LatencyHistogram wakeup_latency;
  LatencyHistogram exec_time;
  uint64_t cycles = 0;
  uint64_t overruns = 0;         // cycles that ended after the next release
  uint64_t skipped_periods = 0;  // releases never run (skip policy, or beyond the catch-up bound)
  // Cycle numbers of the first wake-ups beyond the histogram file's range (cyclictest's "overflow
  // at cycle"; kCyclictestBins µs).
  std::array<uint64_t, 16> overflow_cycles{};
  uint64_t overflow_cycles_recorded = 0;
};

class PeriodicLoop {
 public:
  PeriodicLoop(LoopConfig config, CyclicTask& task);
  ~PeriodicLoop();
  PeriodicLoop(const PeriodicLoop&) = delete;
  PeriodicLoop& operator=(const PeriodicLoop&) = delete;

  // Starts the thread and returns once it has applied its configuration (grant() is then valid).
  void start();
  // Asks the loop to stop at the next cycle boundary and joins it.
  void stop();
  bool running() const noexcept { return running_.load(std::memory_order_acquire); }

  const RtGrant& grant() const { return grant_; }
  const LoopStats& stats() const { return stats_; }  // read after stop()
  const LoopConfig& config() const { return config_; }

  // Overrun bookkeeping, exposed so it can be tested with a fake clock: given the deadline of the
  // cycle that just ran and the time it ended, returns the next deadline.
  static int64_t schedule_next(const LoopConfig& config, int64_t deadline_ns, int64_t end_ns,
                               LoopStats& stats) noexcept;

 private:
  void run();

  LoopConfig config_;
  CyclicTask& task_;
  RtGrant grant_;
  LoopStats stats_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> running_{false};
  std::atomic<bool> configured_{false};
  std::thread thread_;
};

}  // namespace hil::rt
