#pragma once
// The real cut behind a link_down event on a pty: the rig hangs up the pty's slave side
// (ioctl TIOCVHANGUP), as a modem drops its carrier. Every file the DUT has open on it then reads
// end-of-file and fails writes with EIO, and the DUT must close and reopen the device; the rig's
// master sees POLLHUP until it does. The frames of the event's whole duration are discarded as
// well (FaultyLink), so a DUT that reopens at once still sees the link down for T.
//
// The DUT is handed a symlink to the slave in a directory the rig makes (and removes): the link
// code never reopens a /dev/pts/N path itself (serial_port.hpp: a freed number may go to another
// rig), but it does reopen a rig-owned link. The hang-up is done by a service thread that the loop
// wakes with one write(2) to an eventfd: an ioctl on a tty takes the tty's locks, which the loop
// thread must not wait for.
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "hil/rig/faulty_link.hpp"
#include "hil/rig/pty_link.hpp"

namespace hil::rig {

// "" when this process may hang up `slave_path` (TIOCVHANGUP needs CAP_SYS_ADMIN); otherwise why
// not.
std::string pty_hangup_problem(const std::string& slave_path);

class PtyHangup final : public LinkCut {
 public:
  // Makes the DUT's symlink and starts the service thread. Throws std::runtime_error.
  explicit PtyHangup(std::string slave_path);
  ~PtyHangup() override;  // stops the thread, removes the symlink and its directory
  PtyHangup(const PtyHangup&) = delete;
  PtyHangup& operator=(const PtyHangup&) = delete;

  // RT-safe: one write(2) on an eventfd. The slave is hung up shortly after, off the loop.
  void cut() noexcept override;
  void restore() noexcept override {}  // the DUT reopens the device itself

  // The device path for the DUT command's {tty}.
  const std::string& dut_path() const noexcept { return link_.path(); }
  uint64_t hangups() const noexcept { return done_.load(std::memory_order_relaxed); }
  uint64_t failures() const noexcept { return failed_.load(std::memory_order_relaxed); }

 private:
  void serve() noexcept;

  std::string slave_path_, dir_;
  PtyLink link_;
  int wake_fd_ = -1;  // eventfd: the loop's requests, and one more from the destructor to stop
  std::atomic<uint64_t> done_{0}, failed_{0};
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace hil::rig
