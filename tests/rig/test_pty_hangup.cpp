// link_down with hang_up on a pty: the DUT's open file really hangs up (end-of-file, EIO), the
// rig's master sees the hang-up and the DUT's return through the rig-owned symlink, and the link
// and its directory are gone after the run.
#include "hil/rig/pty_hangup.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "hil/link/framed_link.hpp"
#include "hil/link/frames.hpp"
#include "hil/link/serial_port.hpp"

namespace {

using hil::link::FramedLink;
using hil::link::LinkState;
using hil::link::SerialPort;

struct Count final : hil::link::FrameHandler {
  int frames = 0;
  void on_frame(const hil::link::Frame&, int64_t) noexcept override { ++frames; }
};

// Polls `link` until `done()` or 3 s.
template <class Done>
bool poll_until(FramedLink& link, Count& c, Done done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < until) {
    link.receive(c);
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

TEST(PtyHangup, TheDutHangsUpAndComesBackThroughTheRigsLink) {
  if (!hil::rig::pty_hangup_problem("the pty").empty()) {
    GTEST_FAIL() << "this test needs CAP_SYS_ADMIN (CI runs as root): "
                 << hil::rig::pty_hangup_problem("the pty");
  }
  FramedLink rig(SerialPort::create_pty_master(921600));
  const std::string slave(rig.name());
  std::string dir;
  {
    hil::rig::PtyHangup hangup(slave);
    const std::string dut_path = hangup.dut_path();
    dir = std::filesystem::path(dut_path).parent_path().string();
    EXPECT_EQ(std::filesystem::read_symlink(dut_path).string(), slave);
    FramedLink dut(SerialPort::open_device(dut_path, 921600));
    Count at_rig, at_dut;
    hil::link::Heartbeat hb{};
    ASSERT_TRUE(dut.send(hb));
    ASSERT_TRUE(poll_until(rig, at_rig, [&] { return at_rig.frames == 1; }));

    hangup.cut();
    // The DUT's file is hung up: it goes down, closes, and reopens the link 500 ms later.
    ASSERT_TRUE(poll_until(dut, at_dut, [&] { return dut.state() == LinkState::kDown; }));
    EXPECT_EQ(dut.stats().hangups, 1u);
    ASSERT_TRUE(poll_until(rig, at_rig, [&] { return rig.stats().hangups == 1; }));
    ASSERT_TRUE(poll_until(dut, at_dut, [&] { return dut.stats().reconnects == 1; }));
    ASSERT_TRUE(dut.send(hb));
    ASSERT_TRUE(poll_until(rig, at_rig, [&] { return at_rig.frames == 2; }));
    EXPECT_EQ(rig.stats().reconnects, 1u);
    EXPECT_EQ(hangup.hangups(), 1u);
    EXPECT_EQ(hangup.failures(), 0u);
  }
  EXPECT_FALSE(std::filesystem::exists(dir)) << dir << " left behind";
}

TEST(PtyHangup, WithoutAPtyTheHangUpFailsAndIsCounted) {
  hil::rig::PtyHangup hangup("/nonexistent/pts/99");
  hangup.cut();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (hangup.failures() == 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(hangup.failures(), 1u);
  EXPECT_EQ(hangup.hangups(), 0u);
}

}  // namespace
