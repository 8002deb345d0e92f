#pragma once
// The one way a hil process stops on SIGINT/SIGTERM (issue 12): both signals are blocked in every
// thread and taken synchronously (sigtimedwait), so no handler runs in a random thread and no
// system call is interrupted. The first signal is a stop request; it restores the default action
// and unblocks both in the thread that took it, so a second signal kills the process at once.
//
// Construct it in main() before any thread starts (threads inherit the blocked mask; a thread
// created earlier would take the signal with its default action). One per process.
#include <signal.h>

#include <atomic>
#include <cstdint>

namespace hil::rt {

class StopSignals {
 public:
  // Blocks SIGINT and SIGTERM in the calling thread (Linux keeps a blocked signal pending even if
  // it is ignored, e.g. SIGINT under nohup; the first one then restores the default action).
  StopSignals() noexcept;
  // Restores the calling thread's previous signal mask.
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // Waits up to timeout_ns (<= 0: only looks) for SIGINT/SIGTERM. True once a stop was requested,
  // now or earlier. Any thread may call it.
  bool wait_ns(int64_t timeout_ns) noexcept;
  // Non-blocking: has a stop been requested?
  bool requested() noexcept { return wait_ns(0); }
  // The signal that requested the stop, 0 if none.
  int signal_number() const noexcept { return signal_.load(std::memory_order_acquire); }

 private:
  sigset_t set_{};
  sigset_t previous_{};
  std::atomic<int> signal_{0};
};

}  // namespace hil::rt
