#include "hil/link/serial_port.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace hil::link {
namespace {

struct BaudEntry {
  int baud;
  speed_t speed;
};

constexpr std::array<BaudEntry, 18> kBaudTable{{
    {9600, B9600},
    {19200, B19200},
    {38400, B38400},
    {57600, B57600},
    {115200, B115200},
    {230400, B230400},
    {460800, B460800},
    {500000, B500000},
    {576000, B576000},
    {921600, B921600},
    {1000000, B1000000},
    {1152000, B1152000},
    {1500000, B1500000},
    {2000000, B2000000},
    {2500000, B2500000},
    {3000000, B3000000},
    {3500000, B3500000},
    {4000000, B4000000},
}};

constexpr std::array<int, kBaudTable.size()> make_baud_list() {
  std::array<int, kBaudTable.size()> list{};
  for (std::size_t i = 0; i < kBaudTable.size(); ++i) list[i] = kBaudTable[i].baud;
  return list;
}
constexpr std::array<int, kBaudTable.size()> kBaudList = make_baud_list();

bool speed_for(int baud, speed_t& speed) noexcept {
  for (const auto& entry : kBaudTable) {
    if (entry.baud == baud) {
      speed = entry.speed;
      return true;
    }
  }
  return false;
}

// Raw 8N1, no flow control. Returns 0 or an errno value.
int configure_tty(int fd, speed_t speed) noexcept {
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) return errno;
  ::cfmakeraw(&tio);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  // VMIN = 1 with O_NONBLOCK: an empty read fails with EAGAIN. VMIN = 0 would make it return 0,
  // which is indistinguishable from the EOF a hung-up tty returns.
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0) return errno;
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) return errno;
  // tcsetattr succeeds if any change was applied: read back the rate.
  termios check{};
  if (::tcgetattr(fd, &check) != 0) return errno;
  if (::cfgetospeed(&check) != speed || ::cfgetispeed(&check) != speed) return EINVAL;
  return 0;
}

constexpr int kOpenFlags = O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC;

// Opens and configures a tty device; returns the fd or -errno.
int open_tty(const char* path, speed_t speed, bool& not_a_tty) noexcept {
  not_a_tty = false;
  const int fd = ::open(path, kOpenFlags);
  if (fd < 0) return -errno;
  if (::isatty(fd) == 0) {
    not_a_tty = true;
    ::close(fd);
    return -ENOTTY;
  }
  const int err = configure_tty(fd, speed);
  if (err != 0) {
    ::close(fd);
    return -err;
  }
  ::tcflush(fd, TCIOFLUSH);  // drop bytes queued before we opened (e.g. for a previous reader)
  return fd;
}

// Unix98 pty slaves have majors 136..143 (Documentation/admin-guide/devices.txt).
bool opened_as_pty_slave_node(const std::string& path, int fd) noexcept {
  struct stat fd_stat {};
  struct stat path_stat {};
  if (::fstat(fd, &fd_stat) != 0 || !S_ISCHR(fd_stat.st_mode)) return false;
  const unsigned dev_major = major(fd_stat.st_rdev);
  if (dev_major < 136 || dev_major > 143) return false;
  return ::lstat(path.c_str(), &path_stat) == 0 && !S_ISLNK(path_stat.st_mode);
}

IoStatus classify_errno(int err) noexcept {
  switch (err) {
    case EAGAIN:
#if EWOULDBLOCK != EAGAIN
    case EWOULDBLOCK:
#endif
    case EINTR:
      return IoStatus::kWouldBlock;
    case EIO:
    case ENXIO:
    case ENODEV:
    case EPIPE:
      return IoStatus::kHangup;
    default:
      return IoStatus::kError;
  }
}

}  // namespace

SerialPort::SerialPort(int fd, std::string path, int baud, bool pty_master,
                       bool direct_pty_slave) noexcept
    : fd_(fd),
      path_(std::move(path)),
      baud_(baud),
      pty_master_(pty_master),
      direct_pty_slave_(direct_pty_slave) {}

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      path_(std::move(other.path_)),
      baud_(other.baud_),
      pty_master_(other.pty_master_),
      direct_pty_slave_(other.direct_pty_slave_) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    baud_ = other.baud_;
    pty_master_ = other.pty_master_;
    direct_pty_slave_ = other.direct_pty_slave_;
  }
  return *this;
}

SerialPort::~SerialPort() {
  close();
}

SerialPort SerialPort::open_device(const std::string& path, int baud) {
  speed_t speed{};
  if (!speed_for(baud, speed)) {
    throw std::runtime_error("serial port '" + path + "': baud rate " + std::to_string(baud) +
                             " is not supported; allowed: " + supported_baud_rates_text());
  }
  bool not_a_tty = false;
  const int fd = open_tty(path.c_str(), speed, not_a_tty);
  if (fd < 0) {
    const std::string what = not_a_tty ? "serial port '" + path + "': not a terminal device"
                                       : "serial port '" + path + "': cannot open/configure at " +
                                             std::to_string(baud) + " baud";
    throw std::system_error(-fd, std::generic_category(), what);
  }
  return SerialPort(fd, path, baud, false, opened_as_pty_slave_node(path, fd));
}

SerialPort SerialPort::create_pty_master(int baud) {
  speed_t speed{};
  if (!speed_for(baud, speed)) {
    throw std::runtime_error("pty master: baud rate " + std::to_string(baud) +
                             " is not supported; allowed: " + supported_baud_rates_text());
  }
  const int fd = ::posix_openpt(kOpenFlags);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "posix_openpt");
  auto fail = [fd](const char* what) {
    const int err = errno;
    ::close(fd);
    throw std::system_error(err, std::generic_category(), what);
  };
  if (::grantpt(fd) != 0) fail("grantpt");
  if (::unlockpt(fd) != 0) fail("unlockpt");
  std::array<char, 128> name{};
  if (::ptsname_r(fd, name.data(), name.size()) != 0) fail("ptsname_r");
  // On Linux termios requests on the master act on the slave side: raw before anyone opens it.
  const int err = configure_tty(fd, speed);
  if (err != 0) {
    errno = err;
    fail("pty master: configure termios");
  }
  return SerialPort(fd, std::string(name.data()), baud, true);
}

IoResult SerialPort::read_some(std::span<uint8_t> buf) noexcept {
  if (fd_ < 0) return {IoStatus::kError, 0, EBADF};
  if (buf.empty()) return {IoStatus::kOk, 0, 0};
  const ssize_t n = ::read(fd_, buf.data(), buf.size());
  if (n > 0) return {IoStatus::kOk, static_cast<std::size_t>(n), 0};
  if (n == 0) return {IoStatus::kHangup, 0, 0};  // EOF: the pty master side is gone
  const int err = errno;
  return {classify_errno(err), 0, err == EINTR || err == EAGAIN ? 0 : err};
}

IoResult SerialPort::write_some(std::span<const uint8_t> buf) noexcept {
  if (fd_ < 0) return {IoStatus::kError, 0, EBADF};
  if (buf.empty()) return {IoStatus::kOk, 0, 0};
  const ssize_t n = ::write(fd_, buf.data(), buf.size());
  if (n >= 0) return {IoStatus::kOk, static_cast<std::size_t>(n), 0};
  const int err = errno;
  return {classify_errno(err), 0, err == EINTR || err == EAGAIN ? 0 : err};
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

bool SerialPort::reopen() noexcept {
  if (pty_master_ || direct_pty_slave_) return false;
  close();
  speed_t speed{};
  if (!speed_for(baud_, speed)) return false;
  bool not_a_tty = false;
  const int fd = open_tty(path_.c_str(), speed, not_a_tty);
  if (fd < 0) return false;
  fd_ = fd;
  return true;
}

std::span<const int> SerialPort::supported_baud_rates() noexcept {
  return kBaudList;
}

bool SerialPort::is_supported_baud(int baud) noexcept {
  speed_t speed{};
  return speed_for(baud, speed);
}

std::string SerialPort::supported_baud_rates_text() {
  std::string text;
  for (const int baud : kBaudList) {
    if (!text.empty()) text += ", ";
    text += std::to_string(baud);
  }
  return text;
}

}  // namespace hil::link
