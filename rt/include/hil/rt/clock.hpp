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

// A time source a real-time class reads instead of calling monotonic_ns() itself, so tests can
// drive it with a fake clock. A plain function pointer and context: no allocation, no virtual
// call, and the default is CLOCK_MONOTONIC.
struct Clock {
  using NowFn = int64_t (*)(const void* context) noexcept;
  NowFn now_fn = [](const void*) noexcept { return monotonic_ns(); };
  const void* context = nullptr;
  int64_t now_ns() const noexcept { return now_fn(context); }
};

// Sleeps until an absolute CLOCK_MONOTONIC time; restarts after signals (EINTR).
inline void sleep_until_ns(int64_t deadline_ns) noexcept {
  const timespec ts = to_timespec(deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace hil::rt
