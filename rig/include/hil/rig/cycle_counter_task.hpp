#pragma once
// Wraps the rig's cyclic task and publishes how many cycles it has run, so that a non-RT thread
// (the systemd watchdog) can tell a loop that is really cycling from one that is stalled. It also
// carries the stall test hook (--debug-stall-after, --debug-stall-for), which exists only to test
// that watchdog.
#include <atomic>
#include <cstdint>

#include "hil/rt/periodic_loop.hpp"

namespace hil::rig {

class CycleCounterTask final : public rt::CyclicTask {
 public:
  // stall_after_ns < 0: never stall. Otherwise the first cycle that wakes stall_after_ns or more
  // after the first cycle blocks (sleeping in 1 ms steps) for stall_for_ns, or until
  // release_stall() is called when stall_for_ns < 0. It stalls once.
  explicit CycleCounterTask(rt::CyclicTask& inner, int64_t stall_after_ns = -1,
                            int64_t stall_for_ns = -1) noexcept;

  void on_start() override;
  // RT-safe while the stall hook is not armed: forwards the cycle and bumps an atomic counter.
  void on_cycle(const rt::CycleInfo& info) noexcept override;
  void on_stop() override;

  // Any thread: cycles completed so far.
  uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_acquire); }
  // Any thread: true while the stall hook holds the loop thread.
  bool stalled() const noexcept { return stalled_.load(std::memory_order_acquire); }
  // Any thread: ends a stall (now or in the future); call before PeriodicLoop::stop().
  void release_stall() noexcept { release_.store(true, std::memory_order_release); }

 private:
  rt::CyclicTask& inner_;
  int64_t stall_after_ns_;
  int64_t stall_for_ns_;
  bool stalled_once_ = false;
  int64_t first_woke_ns_ = -1;
  std::atomic<uint64_t> cycles_{0};
  std::atomic<bool> stalled_{false};
  std::atomic<bool> release_{false};
};

}  // namespace hil::rig
