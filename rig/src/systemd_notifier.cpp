#include "hil/rig/systemd_notifier.hpp"

#include <systemd/sd-daemon.h>

#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <cstring>

namespace hil::rig {
namespace {

// Counter checks (and pings, while the loop cycles) per WATCHDOG_USEC; see the header.
constexpr uint64_t kChecksPerTimeout = 10;

// The ping thread's SCHED_FIFO priority. A rig's threads other than its loop and its publisher
// are SCHED_OTHER (CPUSchedulingResetOnFork=), and another rig starting on the same CPU runs its
// start-up (mlockall, the heap reserve: seconds on a slow machine) at SCHED_FIFO 10. A
// SCHED_OTHER ping thread was starved by that for over WatchdogSec= and a healthy rig was killed
// (seen in the systemd guest). Above 10, far below the loops' 80; it runs for microseconds.
constexpr int kWatchdogThreadFifoPriority = 20;

}  // namespace

SystemdNotifier::SystemdNotifier(std::function<uint64_t()> cycle_count)
    : cycle_count_(std::move(cycle_count)) {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket != nullptr && socket[0] != '\0';
  uint64_t usec = 0;
  // > 0 only when WATCHDOG_USEC is set (and WATCHDOG_PID, if set, names this process).
  if (enabled_ && sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    timeout_ = std::chrono::microseconds(static_cast<int64_t>(usec));
    ping_period_ = std::chrono::microseconds(static_cast<int64_t>(usec / kChecksPerTimeout));
  }
}

SystemdNotifier::~SystemdNotifier() {
  stop_watchdog();
}

void SystemdNotifier::send(const std::string& message) {
  if (!enabled_) return;
  const int rc = sd_notify(0, message.c_str());
  if (rc < 0) spdlog::warn("sd_notify failed: {}", rc);
}

bool SystemdNotifier::notify_ready_when_cycling(std::chrono::milliseconds timeout,
                                                const std::string& status) {
  const uint64_t before = cycle_count_();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (cycle_count_() == before) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  send("READY=1\nSTATUS=" + status);
  if (enabled_ && ping_period_.count() > 0 && !watchdog_.joinable()) {
    watchdog_ = std::thread([this] { watchdog_main(); });
    sched_param sp{};
    sp.sched_priority = kWatchdogThreadFifoPriority;
    const int rc = pthread_setschedparam(watchdog_.native_handle(), SCHED_FIFO, &sp);
    watchdog_thread_note_ =
        rc == 0 ? fmt::format("SCHED_FIFO {}", kWatchdogThreadFifoPriority)
                : fmt::format("SCHED_OTHER (SCHED_FIFO {} refused: {}; LimitRTPRIO= too low?)",
                              kWatchdogThreadFifoPriority, std::strerror(rc));
  }
  return true;
}

void SystemdNotifier::notify_status(const std::string& status) {
  send("STATUS=" + status);
}

void SystemdNotifier::notify_stopping(const std::string& status) {
  stop_watchdog();
  send("STOPPING=1\nSTATUS=" + status);
}

void SystemdNotifier::stop_watchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (watchdog_.joinable()) watchdog_.join();
}

void SystemdNotifier::watchdog_main() {
  // Ping only when the loop completed at least one cycle since the previous check: a hung loop
  // thread then stops the pings, and systemd's WatchdogSec= kills and restarts the service. A
  // stall is logged once it lasts a quarter of the timeout (shorter hiccups are normal on a
  // loaded host and cost nothing), and again with its length when the loop cycles again.
  using Clock = std::chrono::steady_clock;
  uint64_t last = cycle_count_();
  Clock::time_point last_advance = Clock::now();
  bool reported_stall = false;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, ping_period_, [this] { return stop_; })) {
    const uint64_t now = cycle_count_();
    const Clock::time_point at = Clock::now();
    if (now != last) {
      send("WATCHDOG=1");
      if (reported_stall) {
        const auto stalled_ms =
            std::chrono::duration_cast<std::chrono::milliseconds>(at - last_advance).count();
        spdlog::warn("loop cycling again after a stall of about {} ms (watchdog timeout {} ms)",
                     stalled_ms, timeout_.count() / 1000);
        send(fmt::format("STATUS=loop cycling again after a {} ms stall", stalled_ms));
      }
      reported_stall = false;
      last_advance = at;
    } else if (!reported_stall && at - last_advance >= timeout_ / 4) {
      spdlog::error(
          "loop stalled (no cycle for {} ms): withholding the systemd watchdog ping; systemd "
          "restarts the rig if the stall reaches {} ms",
          std::chrono::duration_cast<std::chrono::milliseconds>(at - last_advance).count(),
          timeout_.count() / 1000);
      send("STATUS=loop stalled: watchdog pings withheld");
      reported_stall = true;
    }
    last = now;
  }
}

}  // namespace hil::rig
