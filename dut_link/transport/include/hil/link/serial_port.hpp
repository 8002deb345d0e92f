#pragma once
// One serial endpoint: a tty device (USB serial, a pty slave path) or the master side of a
// pseudo-terminal created by the rig. Non-blocking, raw 8N1, no flow control.

#include <cstddef>
#include <span>
#include <string>

namespace hil::link {

enum class IoStatus {
  kOk,          // `bytes` transferred (> 0 for reads)
  kWouldBlock,  // nothing to read / fd full (EAGAIN, EINTR)
  kHangup,      // far side gone: EIO, ENXIO, ENODEV, EPIPE or a 0-byte read (EOF)
  kError,       // anything else; error_number says what
};

struct IoResult {
  IoStatus status = IoStatus::kOk;
  std::size_t bytes = 0;
  int error_number = 0;  // errno for kHangup/kError, else 0
};

// Owns one fd; move-only. Opened with O_NONBLOCK | O_NOCTTY | O_CLOEXEC; termios raw
// (cfmakeraw), 8 data bits, no parity, 1 stop bit, CLOCAL | CREAD, no RTS/CTS and no XON/XOFF,
// VMIN = 1, VTIME = 0 (with O_NONBLOCK an empty read is EAGAIN, a 0-byte read means hang-up).
class SerialPort {
 public:
  // Opens a tty (or a pty slave path), applies the settings above and discards input that was
  // pending before the open (stale bytes a previous reader left). Throws std::runtime_error
  // naming the path and the allowed rates if `baud` is not one of supported_baud_rates(), and
  // std::system_error naming the path if it cannot be opened or is not a terminal.
  static SerialPort open_device(const std::string& path, int baud);

  // posix_openpt + grantpt + unlockpt, with the settings above applied through the master (on
  // Linux that configures the slave side too, so nothing the rig writes before the DUT opens the
  // slave is echoed or translated). Keeps no slave fd open: that would hide the far side's
  // hang-ups. Throws std::system_error on failure.
  static SerialPort create_pty_master(int baud);

  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  // Device path; for a pty master the slave path (/dev/pts/N) to give to the far side.
  const std::string& path() const { return path_; }
  int fd() const noexcept { return fd_; }
  int baud() const noexcept { return baud_; }
  bool is_open() const noexcept { return fd_ >= 0; }
  bool is_pty_master() const noexcept { return pty_master_; }
  // Opened as /dev/pts/N itself (not through a symlink such as the rig's --pty-link): such a
  // port is never reopened, see reopen().
  bool is_direct_pty_slave() const noexcept { return direct_pty_slave_; }

  // One non-blocking read(2). RT-safe.
  IoResult read_some(std::span<uint8_t> buf) noexcept;
  // One non-blocking write(2); may be partial. An empty buffer makes no syscall. RT-safe.
  IoResult write_some(std::span<const uint8_t> buf) noexcept;

  // Closes the fd (a pty master cannot be reopened afterwards). RT-safe (bounded syscall).
  void close() noexcept;
  // Device ports only: closes and opens path() again with the same settings. Returns false if
  // that fails (the port is then closed), for a pty master, and for a pty slave opened as
  // /dev/pts/N: once its master has closed, that number is free and the next pty created on the
  // machine (another rig's) gets it, so reopening would connect to a stranger. A symlink the rig
  // owns (--pty-link) is reopened: a restarted rig re-creates it. RT-safe: bounded non-blocking
  // syscalls, no allocation.
  bool reopen() noexcept;

  // 9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 576000, 921600, 1000000, 1152000,
  // 1500000, 2000000, 2500000, 3000000, 3500000, 4000000.
  static std::span<const int> supported_baud_rates() noexcept;
  static bool is_supported_baud(int baud) noexcept;
  // "9600, 19200, ..., 4000000" for error messages.
  static std::string supported_baud_rates_text();

 private:
  SerialPort(int fd, std::string path, int baud, bool pty_master,
             bool direct_pty_slave = false) noexcept;

  int fd_ = -1;
  std::string path_;
  int baud_ = 0;
  bool pty_master_ = false;
  bool direct_pty_slave_ = false;
};

}  // namespace hil::link
