#include "hil/rt/stop_signals.hpp"

#include <pthread.h>

#include <algorithm>
#include <cerrno>

#include "hil/rt/clock.hpp"

namespace hil::rt {

StopSignals::StopSignals() noexcept {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set_, &previous_);
}

StopSignals::~StopSignals() {
  pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
}

bool StopSignals::wait_ns(int64_t timeout_ns) noexcept {
  if (signal_number() != 0) return true;
  const int64_t deadline_ns = monotonic_ns() + std::max<int64_t>(timeout_ns, 0);
  for (;;) {
    const timespec ts = to_timespec(std::max<int64_t>(deadline_ns - monotonic_ns(), 0));
    const int sig = sigtimedwait(&set_, nullptr, &ts);
    if (sig == SIGINT || sig == SIGTERM) {
      int none = 0;
      signal_.compare_exchange_strong(none, sig, std::memory_order_acq_rel);
      // A second signal kills: default action, and this thread no longer blocks it.
      ::signal(SIGINT, SIG_DFL);
      ::signal(SIGTERM, SIG_DFL);
      pthread_sigmask(SIG_UNBLOCK, &set_, nullptr);
      return true;
    }
    // EINTR: another signal's handler ran; wait out the rest. EAGAIN: timed out.
    if (!(sig < 0 && errno == EINTR && monotonic_ns() < deadline_ns)) break;
  }
  return signal_number() != 0;
}

}  // namespace hil::rt
