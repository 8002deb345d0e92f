#include "hil/rig/systemd_notifier.hpp"

#include <systemd/sd-daemon.h>

#include <spdlog/spdlog.h>
#include <cstdlib>

namespace hil::rig {

SystemdNotifier::SystemdNotifier(std::function<uint64_t()> cycle_count)
    : cycle_count_(std::move(cycle_count)) {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket != nullptr && socket[0] != '\0';
  uint64_t usec = 0;
  // > 0 only when WATCHDOG_USEC is set (and WATCHDOG_PID, if set, names this process).
  if (enabled_ && sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    ping_period_ = std::chrono::microseconds(static_cast<int64_t>(usec / 2));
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
  // thread then stops the pings, and systemd's WatchdogSec= kills and restarts the service.
  uint64_t last = cycle_count_();
  bool reported_stall = false;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, ping_period_, [this] { return stop_; })) {
    const uint64_t now = cycle_count_();
    if (now != last) {
      send("WATCHDOG=1");
      if (reported_stall) {
        spdlog::warn("loop cycling again: watchdog pings resumed");
        send("STATUS=loop cycling again");
      }
      reported_stall = false;
    } else if (!reported_stall) {
      spdlog::error("loop stalled (no cycle in {} us): withholding the systemd watchdog ping",
                    ping_period_.count());
      send("STATUS=loop stalled: watchdog pings withheld");
      reported_stall = true;
    }
    last = now;
  }
}

}  // namespace hil::rig
