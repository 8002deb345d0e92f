#pragma once
// CLOCK_MONOTONIC helpers. Every timestamp in the rig is nanoseconds on this clock, so times taken
// by different processes on the same host (rig, firmware, monitor) are directly comparable.
#include <time.h>

#include <cerrno>

#include <cstdint>

namespace hil::rt {

inline constexpr int64_t kNsPerSec = 1'000'000'000;

inline int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerSec + ts.tv_nsec;
}

inline timespec to_timespec(int64_t ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerSec);
  ts.tv_nsec = static_cast<long>(ns % kNsPerSec);
  return ts;
}

// Sleeps until an absolute CLOCK_MONOTONIC time; restarts after signals (EINTR).
inline void sleep_until_ns(int64_t deadline_ns) noexcept {
  const timespec ts = to_timespec(deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace hil::rt
