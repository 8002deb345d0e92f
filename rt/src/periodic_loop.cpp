#include "hil/rt/periodic_loop.hpp"

#include <pthread.h>
#include <unistd.h>

#include "hil/rt/clock.hpp"
#include "hil/rt/cyclictest_format.hpp"

namespace hil::rt {
namespace {
// Wake-ups the histogram file counts as overflows (its range is kCyclictestBins µs).
constexpr int64_t kOverflowLatencyNs = static_cast<int64_t>(kCyclictestBins) * 1000;
}  // namespace

const char* to_string(OverrunPolicy policy) noexcept {
  return policy == OverrunPolicy::kSkip ? "skip" : "catch-up";
}

const std::map<std::string, OverrunPolicy>& overrun_policy_names() {
  static const std::map<std::string, OverrunPolicy> names = {{"skip", OverrunPolicy::kSkip},
                                                             {"catch-up", OverrunPolicy::kCatchUp}};
  return names;
}

PeriodicLoop::PeriodicLoop(LoopConfig config, CyclicTask& task) : config_(config), task_(task) {}

PeriodicLoop::~PeriodicLoop() {
  stop();
}

void PeriodicLoop::start() {
  stop_requested_.store(false);
  configured_.store(false);
  thread_ = std::thread([this] { run(); });
  // Wait until the thread has set itself up so the caller can print what was granted.
  while (!configured_.load(std::memory_order_acquire)) std::this_thread::yield();
}

void PeriodicLoop::stop() {
  stop_requested_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

int64_t PeriodicLoop::schedule_next(const LoopConfig& config, int64_t deadline_ns, int64_t end_ns,
                                    LoopStats& stats) noexcept {
  const int64_t next = deadline_ns + config.period_ns;
  if (end_ns <= next) return next;
  ++stats.overruns;
  // Releases that passed while this cycle ran: deadline + k * period for k = 1..passed.
  const auto passed = static_cast<uint64_t>((end_ns - deadline_ns) / config.period_ns);
  uint64_t skipped = passed;
  if (config.overrun_policy == OverrunPolicy::kCatchUp) {
    skipped = passed > config.max_catch_up_periods ? passed - config.max_catch_up_periods : 0;
  }
  stats.skipped_periods += skipped;
  return next + static_cast<int64_t>(skipped) * config.period_ns;
}

void PeriodicLoop::run() {
  // Named so ps/top/trace tools (and the tests) can tell the loop thread apart.
  pthread_setname_np(pthread_self(), "hil-loop");
  grant_.thread_id = static_cast<long>(::gettid());
  if (config_.thread.lock_memory) {
    lock_process_memory(grant_);
  } else {
    grant_.memory_locked = true;  // nothing asked, nothing missing
    grant_.notes.emplace_back("memory: locking not asked");
  }
  apply_to_current_thread(config_.thread, grant_);
  task_.on_start();
  running_.store(true, std::memory_order_release);
  configured_.store(true, std::memory_order_release);

  int64_t deadline = monotonic_ns() + config_.period_ns;
  deadline -= deadline % config_.period_ns;  // align to the period grid
  const int64_t first_deadline = deadline;
  for (uint64_t cycle = 0; !stop_requested_.load(std::memory_order_acquire); ++cycle) {
    sleep_until_ns(deadline);  // returns at once for a late (catch-up) release
    CycleInfo info;
    info.cycle = cycle;
    info.period_index = static_cast<uint64_t>((deadline - first_deadline) / config_.period_ns);
    info.deadline_ns = deadline;
    info.woke_ns = monotonic_ns();
    info.latency_ns = info.woke_ns - deadline;
    stats_.wakeup_latency.record(info.latency_ns);
    if (info.latency_ns >= kOverflowLatencyNs &&
        stats_.overflow_cycles_recorded++ < stats_.overflow_cycles.size()) {
      stats_.overflow_cycles[stats_.overflow_cycles_recorded - 1] = cycle;
    }
    task_.on_cycle(info);
    const int64_t end = monotonic_ns();
    stats_.exec_time.record(end - info.woke_ns);
    ++stats_.cycles;
    deadline = schedule_next(config_, deadline, end, stats_);
  }
  task_.on_stop();
  running_.store(false, std::memory_order_release);
}

}  // namespace hil::rt
