#include "hil/rig/pty_hangup.hpp"

#include <fcntl.h>
#include <linux/capability.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace hil::rig {
namespace {

// 0 on success, else errno.
int hang_up(const std::string& slave_path) noexcept {
  const int fd = ::open(slave_path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return errno;
  const int rc = ::ioctl(fd, TIOCVHANGUP);
  const int err = rc == 0 ? 0 : errno;
  ::close(fd);
  return err;
}

}  // namespace

std::string pty_hangup_problem(const std::string& slave_path) {
  // Asked of the kernel, not tried: a trial hang-up would leave the master with a closed-slave
  // state, a false link_down at start.
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  std::array<__user_cap_data_struct, _LINUX_CAPABILITY_U32S_3> data{};
  if (::syscall(SYS_capget, &header, data.data()) != 0)
    return std::string("capget: ") + std::strerror(errno);
  constexpr unsigned kWord = CAP_SYS_ADMIN / 32, kBit = CAP_SYS_ADMIN % 32;
  if ((data[kWord].effective & (1u << kBit)) == 0)
    return "TIOCVHANGUP on " + slave_path + " needs CAP_SYS_ADMIN, which this process lacks";
  return "";
}

PtyHangup::PtyHangup(std::string slave_path) : slave_path_(std::move(slave_path)) {
  std::string dir_template = "/tmp/hil-rig-hangup-XXXXXX";
  if (::mkdtemp(dir_template.data()) == nullptr)
    throw std::runtime_error(std::string("link_down: cannot make a directory in /tmp: ") +
                             std::strerror(errno));
  dir_ = dir_template;
  try {
    link_ = PtyLink(dir_ + "/tty", slave_path_);
  } catch (...) {
    ::rmdir(dir_.c_str());
    throw;
  }
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) {
    link_.remove();
    ::rmdir(dir_.c_str());
    throw std::runtime_error(std::string("link_down: eventfd: ") + std::strerror(errno));
  }
  thread_ = std::thread([this] { serve(); });
}

PtyHangup::~PtyHangup() {
  stopping_.store(true, std::memory_order_release);
  const uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
  thread_.join();
  ::close(wake_fd_);
  link_.remove();
  ::rmdir(dir_.c_str());
}

void PtyHangup::cut() noexcept {
  const uint64_t one = 1;
  // Cannot block (EFD_NONBLOCK) and cannot fill up (a counter): a bounded syscall.
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

void PtyHangup::serve() noexcept {
  for (;;) {
    pollfd pfd{wake_fd_, POLLIN, 0};
    if (::poll(&pfd, 1, -1) < 0 && errno != EINTR) return;
    if (stopping_.load(std::memory_order_acquire)) return;
    uint64_t requests = 0;
    if (::read(wake_fd_, &requests, sizeof requests) != static_cast<ssize_t>(sizeof requests))
      continue;
    for (uint64_t i = 0; i < requests; ++i) {
      (hang_up(slave_path_) == 0 ? done_ : failed_).fetch_add(1, std::memory_order_relaxed);
    }
  }
}

}  // namespace hil::rig
