#pragma once
// Talks to systemd through libsystemd's sd_notify: READY=1 once the real-time loop cycles,
// WATCHDOG=1 whenever the loop's cycle counter advanced (checked every WATCHDOG_USEC / 10),
// STOPPING=1 on shutdown. Without NOTIFY_SOCKET (not started by systemd) every call is a no-op.
// Nothing here runs on the loop thread: the watchdog has its own thread, at SCHED_FIFO 20 where
// the rlimit allows it (systemd_notifier.cpp says why).
//
// Why a tenth: systemd kills the service when no ping arrived for WATCHDOG_USEC. The gap between
// two pings is at most the loop's stall plus one check period, so a stall of up to 90 % of
// WatchdogSec= is survived (1.8 s of the units' 2 s) and only a longer one is a restart. With the
// check at half of WATCHDOG_USEC, one withheld ping already made a gap of a whole WatchdogSec=.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace hil::rig {

class SystemdNotifier {
 public:
  // cycle_count: returns the loop's completed cycles; called from the watchdog thread.
  explicit SystemdNotifier(std::function<uint64_t()> cycle_count);
  ~SystemdNotifier();  // stops the watchdog thread (does not send STOPPING=1)
  SystemdNotifier(const SystemdNotifier&) = delete;
  SystemdNotifier& operator=(const SystemdNotifier&) = delete;

  // True when NOTIFY_SOCKET is set.
  bool enabled() const noexcept { return enabled_; }
  // A tenth of WATCHDOG_USEC (how often the cycle counter is checked and, if it advanced, a
  // ping sent), or zero when systemd asked for no watchdog.
  std::chrono::microseconds watchdog_ping_period() const noexcept { return ping_period_; }
  // WATCHDOG_USEC, or zero.
  std::chrono::microseconds watchdog_timeout() const noexcept { return timeout_; }
  // The ping thread's scheduling once started ("SCHED_FIFO 20", or why not).
  const std::string& watchdog_thread_note() const noexcept { return watchdog_thread_note_; }

  // Waits up to `timeout` for the cycle count to advance, then sends READY=1 with STATUS=status
  // and starts the watchdog thread. Returns false (and sends nothing) if the loop never cycled.
  bool notify_ready_when_cycling(std::chrono::milliseconds timeout, const std::string& status);
  void notify_status(const std::string& status);
  // Stops the watchdog pings, then sends STOPPING=1.
  void notify_stopping(const std::string& status);

 private:
  void watchdog_main();
  void stop_watchdog();
  void send(const std::string& message);

  std::function<uint64_t()> cycle_count_;
  bool enabled_ = false;
  std::chrono::microseconds ping_period_{0};
  std::chrono::microseconds timeout_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread watchdog_;
  std::string watchdog_thread_note_ = "none (no watchdog)";
};

}  // namespace hil::rig
