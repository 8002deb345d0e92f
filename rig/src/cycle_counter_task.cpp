#include "hil/rig/cycle_counter_task.hpp"

#include <time.h>

#include "hil/rt/clock.hpp"

namespace hil::rig {

CycleCounterTask::CycleCounterTask(rt::CyclicTask& inner, int64_t stall_after_ns,
                                   int64_t stall_for_ns) noexcept
    : inner_(inner), stall_after_ns_(stall_after_ns), stall_for_ns_(stall_for_ns) {}

void CycleCounterTask::on_start() {
  inner_.on_start();
}

void CycleCounterTask::on_cycle(const rt::CycleInfo& info) noexcept {
  if (first_woke_ns_ < 0) first_woke_ns_ = info.woke_ns;
  if (stall_after_ns_ >= 0 && !stalled_once_ && info.woke_ns - first_woke_ns_ >= stall_after_ns_ &&
      !release_.load(std::memory_order_acquire)) {
    // Test hook: hold the loop thread as a hung task would, but stay releasable for shutdown.
    stalled_once_ = true;
    stalled_.store(true, std::memory_order_release);
    const timespec step{0, 1'000'000};
    const int64_t since_ns = rt::monotonic_ns();
    while (!release_.load(std::memory_order_acquire) &&
           (stall_for_ns_ < 0 || rt::monotonic_ns() - since_ns < stall_for_ns_))
      clock_nanosleep(CLOCK_MONOTONIC, 0, &step, nullptr);
    stalled_.store(false, std::memory_order_release);
  }
  inner_.on_cycle(info);
  cycles_.fetch_add(1, std::memory_order_acq_rel);
}

void CycleCounterTask::on_stop() {
  inner_.on_stop();
}

}  // namespace hil::rig
