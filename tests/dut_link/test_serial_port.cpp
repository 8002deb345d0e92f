#include "hil/link/serial_port.hpp"
#include "process.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <system_error>

namespace hil::link {
namespace {

termios attrs(int fd) {
  termios t{};
  EXPECT_EQ(::tcgetattr(fd, &t), 0);
  return t;
}

void expect_raw_8n1(const termios& t) {
  EXPECT_EQ(t.c_lflag & (ICANON | ECHO | ISIG | IEXTEN), 0U);
  EXPECT_EQ(t.c_iflag & (IXON | IXOFF | ICRNL | INLCR | ISTRIP), 0U);
  EXPECT_EQ(t.c_oflag & OPOST, 0U);
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(t.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0U);
  EXPECT_EQ(t.c_cc[VMIN], 1);
  EXPECT_EQ(t.c_cc[VTIME], 0);
}

TEST(SerialPort, PtyMasterIsCloexecNonBlockingRawAndKeepsBaud) {
  SerialPort master = SerialPort::create_pty_master(921600);
  ASSERT_TRUE(master.is_open());
  EXPECT_TRUE(master.is_pty_master());
  EXPECT_EQ(master.path().rfind("/dev/pts/", 0), 0U) << master.path();
  EXPECT_NE(::fcntl(master.fd(), F_GETFD) & FD_CLOEXEC, 0);
  EXPECT_NE(::fcntl(master.fd(), F_GETFL) & O_NONBLOCK, 0);
  const termios t = attrs(master.fd());
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B921600));
  EXPECT_EQ(::cfgetispeed(&t), static_cast<speed_t>(B921600));
  expect_raw_8n1(t);
  EXPECT_EQ(master.baud(), 921600);
}

TEST(SerialPort, DeviceOnPtySlaveIsCloexecNonBlockingRawAndKeepsBaud) {
  SerialPort master = SerialPort::create_pty_master(115200);
  SerialPort dev = SerialPort::open_device(master.path(), 115200);
  EXPECT_FALSE(dev.is_pty_master());
  EXPECT_EQ(dev.path(), master.path());
  EXPECT_NE(::fcntl(dev.fd(), F_GETFD) & FD_CLOEXEC, 0);
  EXPECT_NE(::fcntl(dev.fd(), F_GETFL) & O_NONBLOCK, 0);
  const termios t = attrs(dev.fd());
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B115200));
  expect_raw_8n1(t);
}

TEST(SerialPort, RawModeCarriesEveryByteValueUnchanged) {
  SerialPort master = SerialPort::create_pty_master(115200);
  SerialPort dev = SerialPort::open_device(master.path(), 115200);
  std::array<uint8_t, 256> all{};
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<uint8_t>(i);
  for (SerialPort* from : {&master, &dev}) {
    SerialPort* to = from == &master ? &dev : &master;
    ASSERT_EQ(from->write_some(all).bytes, all.size());
    std::array<uint8_t, 512> got{};
    std::size_t n = 0;
    for (int tries = 0; tries < 10000 && n < all.size(); ++tries) {
      const IoResult r = to->read_some(std::span<uint8_t>(got).subspan(n));
      if (r.status == IoStatus::kOk)
        n += r.bytes;
      else
        ::usleep(100);
    }
    ASSERT_EQ(n, all.size());
    EXPECT_TRUE(std::equal(all.begin(), all.end(), got.begin()));
  }
}

TEST(SerialPort, MasterReadReportsWouldBlockThenDataThenHangup) {
  SerialPort master = SerialPort::create_pty_master(115200);
  std::array<uint8_t, 64> buf{};
  // Slave never opened yet: nothing to read, not a hang-up.
  EXPECT_EQ(master.read_some(buf).status, IoStatus::kWouldBlock);
  {
    SerialPort dev = SerialPort::open_device(master.path(), 115200);
    EXPECT_EQ(master.read_some(buf).status, IoStatus::kWouldBlock);
    const uint8_t msg[] = {1, 2, 3};
    ASSERT_EQ(dev.write_some(msg).bytes, 3U);
  }  // slave closed
  // The last bytes come first, then the hang-up, and it stays that way.
  IoResult r = master.read_some(buf);
  EXPECT_EQ(r.status, IoStatus::kOk);
  EXPECT_EQ(r.bytes, 3U);
  for (int i = 0; i < 3; ++i) {
    r = master.read_some(buf);
    EXPECT_EQ(r.status, IoStatus::kHangup);
    EXPECT_EQ(r.error_number, EIO);
  }
  SerialPort again = SerialPort::open_device(master.path(), 115200);
  EXPECT_EQ(master.read_some(buf).status, IoStatus::kWouldBlock);
}

TEST(SerialPort, SlaveReadReportsHangupWhenMasterCloses) {
  auto master = std::make_unique<SerialPort>(SerialPort::create_pty_master(115200));
  SerialPort dev = SerialPort::open_device(master->path(), 115200);
  std::array<uint8_t, 64> buf{};
  EXPECT_EQ(dev.read_some(buf).status, IoStatus::kWouldBlock);
  master.reset();
  EXPECT_EQ(dev.read_some(buf).status, IoStatus::kHangup);
  const uint8_t msg[] = {1};
  EXPECT_EQ(dev.write_some(msg).status, IoStatus::kHangup);
}

TEST(SerialPort, OpenDeviceDiscardsInputQueuedBeforeTheOpen) {
  SerialPort master = SerialPort::create_pty_master(115200);
  const uint8_t stale[] = {9, 9, 9, 9};
  ASSERT_EQ(master.write_some(stale).bytes, 4U);
  SerialPort dev = SerialPort::open_device(master.path(), 115200);
  std::array<uint8_t, 64> buf{};
  EXPECT_EQ(dev.read_some(buf).status, IoStatus::kWouldBlock);
  // Raw from the start: the master must not have had its bytes echoed back.
  EXPECT_EQ(master.read_some(buf).status, IoStatus::kWouldBlock);
}

TEST(SerialPort, OpenNonexistentPathNamesThePath) {
  const std::string path = "/dev/hil-no-such-tty-4711";
  try {
    SerialPort::open_device(path, 115200);
    FAIL() << "expected an exception";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_EQ(e.code().value(), ENOENT);
  }
}

TEST(SerialPort, InvalidBaudNamesPathAndAllowedRates) {
  SerialPort master = SerialPort::create_pty_master(115200);
  for (int bad : {0, -9600, 12345, 115201, 5000000}) {
    try {
      SerialPort::open_device(master.path(), bad);
      FAIL() << "expected an exception for " << bad;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(master.path()), std::string::npos) << what;
      EXPECT_NE(what.find(std::to_string(bad)), std::string::npos) << what;
      EXPECT_NE(what.find(SerialPort::supported_baud_rates_text()), std::string::npos) << what;
    }
  }
  EXPECT_THROW(SerialPort::create_pty_master(12345), std::runtime_error);
}

TEST(SerialPort, RegularFileIsNotATerminal) {
  char path[] = "/tmp/hil_link_not_a_tty_XXXXXX";
  const int fd = ::mkstemp(path);
  ASSERT_GE(fd, 0);
  ::close(fd);
  try {
    SerialPort::open_device(path, 115200);
    ADD_FAILURE() << "expected an exception";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a terminal"), std::string::npos) << e.what();
  }
  ::unlink(path);
}

TEST(SerialPort, SupportedBaudRates) {
  const auto rates = SerialPort::supported_baud_rates();
  ASSERT_FALSE(rates.empty());
  EXPECT_EQ(rates.front(), 9600);
  EXPECT_EQ(rates.back(), 4000000);
  EXPECT_TRUE(SerialPort::is_supported_baud(115200));
  EXPECT_TRUE(SerialPort::is_supported_baud(921600));
  EXPECT_FALSE(SerialPort::is_supported_baud(1200));
  EXPECT_EQ(SerialPort::supported_baud_rates_text().substr(0, 13), "9600, 19200, ");
  // Every listed rate really is accepted by a tty.
  SerialPort master = SerialPort::create_pty_master(9600);
  for (const int baud : rates) {
    EXPECT_NO_THROW(SerialPort::open_device(master.path(), baud)) << baud;
  }
}

TEST(SerialPort, MoveTransfersTheFd) {
  SerialPort a = SerialPort::create_pty_master(115200);
  const int fd = a.fd();
  SerialPort b = std::move(a);
  EXPECT_EQ(b.fd(), fd);
  EXPECT_FALSE(a.is_open());  // NOLINT(bugprone-use-after-move): moved-from state is specified
  SerialPort c = SerialPort::create_pty_master(115200);
  const int c_fd = c.fd();
  c = std::move(b);
  EXPECT_EQ(c.fd(), fd);
  EXPECT_EQ(::fcntl(c_fd, F_GETFD), -1) << "the replaced fd must be closed";
}

TEST(SerialPort, ReopenDeviceAndNotAMaster) {
  SerialPort master = SerialPort::create_pty_master(115200);
  const std::string link_path = hil::test::make_temp_dir() + "/dut.tty";
  ASSERT_EQ(::symlink(master.path().c_str(), link_path.c_str()), 0);
  SerialPort dev = SerialPort::open_device(link_path, 230400);
  EXPECT_TRUE(dev.reopen());
  EXPECT_TRUE(dev.is_open());
  const termios t = attrs(dev.fd());
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B230400));
  EXPECT_FALSE(master.reopen());
  EXPECT_TRUE(master.is_open()) << "a failed reopen of a master must not close it";
  ::unlink(link_path.c_str());
}

TEST(SerialPort, DirectPtySlavePathIsNeverReopened) {
  SerialPort master = SerialPort::create_pty_master(115200);
  SerialPort dev = SerialPort::open_device(master.path(), 115200);
  EXPECT_TRUE(dev.is_direct_pty_slave());
  EXPECT_FALSE(master.is_direct_pty_slave());
  EXPECT_FALSE(dev.reopen());
}

}  // namespace
}  // namespace hil::link
