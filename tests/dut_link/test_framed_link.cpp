#include "hil/link/framed_link.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <termios.h>

#include <chrono>
#include <memory>
#include <thread>

#include "process.hpp"
#include "pty_test_util.hpp"

namespace hil::link {
namespace {

using test::Endpoint;
using test::pump_until;

SensorFrame sensor(uint32_t seq) {
  SensorFrame s;
  s.seq = seq;
  s.rig_time_ns = 1'000'000LL * seq;
  s.channel_count = 2;
  s.counts = {static_cast<int32_t>(seq), -static_cast<int32_t>(seq), 0, 0};
  return s;
}

ActuatorFrame actuator(uint32_t dut_seq, uint32_t sensor_seq) {
  ActuatorFrame a;
  a.dut_seq = dut_seq;
  a.sensor_seq = sensor_seq;
  a.channel_count = 1;
  a.duty_q15[0] = static_cast<int16_t>(dut_seq % 30000);
  return a;
}

// A rig (pty master) and a DUT (device on the slave path), both up.
struct Pair {
  Pair() : rig(SerialPort::create_pty_master(921600)) {
    dut = std::make_unique<Endpoint>(SerialPort::open_device(rig.link.port().path(), 921600));
  }
  void reopen_dut() {
    dut = std::make_unique<Endpoint>(SerialPort::open_device(rig.link.port().path(), 921600));
  }
  Endpoint rig;
  std::unique_ptr<Endpoint> dut;
};

// Sends one frame each way and checks it arrives.
void expect_frames_flow(Pair& p, uint32_t seq) {
  const std::size_t rig_rx = p.rig.rx.size();
  const std::size_t dut_rx = p.dut->rx.size();
  ASSERT_TRUE(p.rig.link.send(sensor(seq)));
  ASSERT_TRUE(p.dut->link.send(actuator(seq, seq)));
  ASSERT_TRUE(pump_until({&p.rig, p.dut.get()},
                         [&] { return p.rig.rx.size() > rig_rx && p.dut->rx.size() > dut_rx; }));
  EXPECT_EQ(p.dut->rx.back(), Frame(sensor(seq)));
  EXPECT_EQ(p.rig.rx.back(), Frame(actuator(seq, seq)));
}

TEST(FramedLink, FramesFlowBothWaysInOrder) {
  Pair p;
  EXPECT_EQ(p.rig.link.state(), LinkState::kUp);
  EXPECT_EQ(p.dut->link.state(), LinkState::kUp);
  constexpr uint32_t kCount = 2000;
  Heartbeat hb;
  hb.role = Role::kDut;
  uint32_t sent_sensor = 0;
  uint32_t sent_actuator = 0;
  ASSERT_TRUE(pump_until({&p.rig, p.dut.get()}, [&] {
    // Keep a bounded number in flight so nothing is dropped.
    if (sent_sensor < kCount && sent_sensor - p.dut->rx.size() < 50) {
      EXPECT_TRUE(p.rig.link.send(sensor(sent_sensor)));
      ++sent_sensor;
    }
    if (sent_actuator < kCount && sent_actuator + 1 - p.rig.rx.size() < 50) {
      EXPECT_TRUE(p.dut->link.send(actuator(sent_actuator, sent_actuator)));
      ++sent_actuator;
      if (sent_actuator == kCount) {
        EXPECT_TRUE(p.dut->link.send(hb));
      }
    }
    return p.dut->rx.size() == kCount && p.rig.rx.size() == kCount + 1;
  }));
  for (uint32_t i = 0; i < kCount; ++i) {
    EXPECT_EQ(p.dut->rx[i], Frame(sensor(i))) << i;
    EXPECT_EQ(p.rig.rx[i], Frame(actuator(i, i))) << i;
  }
  EXPECT_EQ(p.rig.rx.back(), Frame(hb));
  const LinkStats& rs = p.rig.link.stats();
  const LinkStats& ds = p.dut->link.stats();
  EXPECT_EQ(rs.frames_sent, kCount);
  EXPECT_EQ(ds.frames_sent, kCount + 1);
  EXPECT_EQ(rs.frames_received, kCount + 1);
  EXPECT_EQ(ds.frames_received, kCount);
  EXPECT_EQ(rs.bytes_sent, ds.bytes_received);
  EXPECT_EQ(ds.bytes_sent, rs.bytes_received);
  EXPECT_EQ(rs.decode.errors() + ds.decode.errors(), 0U);
  EXPECT_EQ(rs.tx_dropped + ds.tx_dropped + rs.hangups + ds.hangups, 0U);
  EXPECT_EQ(rs.decode.frames_ok, rs.frames_received);
  EXPECT_EQ(p.rig.link.tx_pending_bytes(), 0U);
}

TEST(FramedLink, SlaveCloseIsOneHangupPollDoesNotSpinAndReopenReconnects) {
  Pair p;
  expect_frames_flow(p, 1);
  p.dut.reset();  // the DUT process goes away: the slave closes

  ASSERT_TRUE(pump_until({&p.rig}, [&] { return p.rig.link.state() == LinkState::kDown; }));
  const LinkStats before = p.rig.link.stats();
  EXPECT_EQ(before.hangups, 1U);
  EXPECT_EQ(before.reconnects, 0U);

  // While down every poll makes exactly one read attempt and delivers nothing.
  const std::size_t rx_before = p.rig.rx.size();
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(p.rig.poll(), 0U);
  const LinkStats& after = p.rig.link.stats();
  EXPECT_EQ(after.read_calls - before.read_calls, 1000U);
  EXPECT_EQ(after.write_calls, before.write_calls);
  EXPECT_EQ(after.hangups, 1U) << "a lasting hang-up counts once";
  EXPECT_EQ(after.decode.errors(), before.decode.errors());
  EXPECT_EQ(after.bytes_received, before.bytes_received);
  EXPECT_EQ(p.rig.rx.size(), rx_before);
  EXPECT_EQ(p.rig.link.state(), LinkState::kDown);

  // Sending while down is dropped and counted, without a syscall.
  EXPECT_FALSE(p.rig.link.send(sensor(2)));
  EXPECT_EQ(p.rig.link.stats().tx_dropped, before.tx_dropped + 1);
  EXPECT_EQ(p.rig.link.stats().write_calls, before.write_calls);

  // A new DUT opens the slave: the next poll sees EAGAIN and the link is up again.
  p.reopen_dut();
  p.rig.poll();
  EXPECT_EQ(p.rig.link.state(), LinkState::kUp);
  EXPECT_EQ(p.rig.link.stats().reconnects, 1U);
  EXPECT_EQ(p.rig.link.stats().hangups, 1U);
  expect_frames_flow(p, 3);
  EXPECT_EQ(p.rig.link.stats().decode.errors(), 0U);
  EXPECT_EQ(p.dut->link.stats().decode.errors(), 0U);

  // And a second cycle counts again.
  p.dut.reset();
  ASSERT_TRUE(pump_until({&p.rig}, [&] { return p.rig.link.state() == LinkState::kDown; }));
  p.reopen_dut();
  p.rig.poll();
  EXPECT_EQ(p.rig.link.stats().hangups, 2U);
  EXPECT_EQ(p.rig.link.stats().reconnects, 2U);
  expect_frames_flow(p, 4);
}

TEST(FramedLink, FramesWrittenJustBeforeTheCloseAreDelivered) {
  Pair p;
  for (uint32_t i = 0; i < 10; ++i) ASSERT_TRUE(p.dut->link.send(actuator(i, i)));
  ASSERT_EQ(p.dut->link.tx_pending_bytes(), 0U);
  p.dut.reset();
  ASSERT_TRUE(pump_until({&p.rig}, [&] { return p.rig.link.state() == LinkState::kDown; }));
  ASSERT_EQ(p.rig.rx.size(), 10U);
  for (uint32_t i = 0; i < 10; ++i) EXPECT_EQ(p.rig.rx[i], Frame(actuator(i, i)));
  EXPECT_EQ(p.rig.link.stats().hangups, 1U);
}

TEST(FramedLink, HangupDropsPartialInputAndQueuedOutput) {
  Pair p;
  // The DUT leaves half a frame behind.
  std::array<uint8_t, kMaxEncodedFrameSize> wire{};
  const std::size_t n = encode_frame(actuator(1, 1), wire);
  ASSERT_EQ(p.dut->link.port().write_some(std::span<const uint8_t>(wire.data(), n / 2)).bytes,
            n / 2);
  p.dut.reset();
  ASSERT_TRUE(pump_until({&p.rig}, [&] { return p.rig.link.state() == LinkState::kDown; }));
  p.reopen_dut();
  p.rig.poll();
  ASSERT_EQ(p.rig.link.state(), LinkState::kUp);
  // The new DUT's first frame is not glued to the old half frame: no error, frame delivered.
  ASSERT_TRUE(p.dut->link.send(actuator(2, 2)));
  ASSERT_TRUE(pump_until({&p.rig}, [&] { return !p.rig.rx.empty(); }));
  EXPECT_EQ(p.rig.rx[0], Frame(actuator(2, 2)));
  EXPECT_EQ(p.rig.link.stats().decode.errors(), 0U);
}

TEST(FramedLink, FullTxBufferDropsWholeFramesOnly) {
  Pair p;
  // The DUT does not read: the pty fills, then the TX ring, then sends are refused.
  uint32_t accepted = 0;
  uint32_t refused = 0;
  for (uint32_t i = 0; i < 20000 && refused < 100; ++i) {
    if (p.rig.link.send(sensor(accepted))) {
      ++accepted;
    } else {
      ++refused;
    }
  }
  ASSERT_EQ(refused, 100U) << "the pty never filled up";
  EXPECT_EQ(p.rig.link.stats().tx_dropped, 100U);
  EXPECT_GT(p.rig.link.tx_pending_bytes(), FramedLink::kTxBufferBytes - kMaxEncodedFrameSize);
  // Drain: every accepted frame arrives exactly once, in order, with no decode error.
  ASSERT_TRUE(pump_until({&p.rig, p.dut.get()}, [&] { return p.dut->rx.size() >= accepted; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  p.dut->poll();
  ASSERT_EQ(p.dut->rx.size(), accepted);
  for (uint32_t i = 0; i < accepted; ++i) ASSERT_EQ(p.dut->rx[i], Frame(sensor(i))) << i;
  EXPECT_EQ(p.dut->link.stats().decode.errors(), 0U);
  EXPECT_EQ(p.rig.link.stats().frames_sent, accepted);
  EXPECT_EQ(p.rig.link.tx_pending_bytes(), 0U);
}

TEST(FramedLink, InvalidFrameIsRejectedAndCounted) {
  Pair p;
  SensorFrame bad;
  bad.channel_count = 0;
  EXPECT_FALSE(p.rig.link.send(bad));
  EXPECT_EQ(p.rig.link.stats().tx_invalid, 1U);
  EXPECT_EQ(p.rig.link.stats().tx_dropped, 0U);
  EXPECT_EQ(p.rig.link.stats().write_calls, 0U);
}

TEST(FramedLink, PollReadsAreBoundedPerCall) {
  Pair p;
  // Far more input than one poll may read.
  for (uint32_t i = 0; i < 400; ++i) ASSERT_TRUE(p.dut->link.send(sensor(i)));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const uint64_t reads_before = p.rig.link.stats().read_calls;
  p.rig.poll();
  EXPECT_LE(p.rig.link.stats().read_calls - reads_before,
            static_cast<uint64_t>(FramedLink::kMaxReadsPerPoll));
  EXPECT_LE(p.rig.link.stats().bytes_received,
            FramedLink::kMaxReadsPerPoll * FramedLink::kReadChunkBytes);
  ASSERT_TRUE(pump_until({&p.rig, p.dut.get()}, [&] { return p.rig.rx.size() == 400; }));
}

TEST(FramedLink, DeviceSideDetectsMasterCloseAndRetriesAtMostEvery500ms) {
  auto rig = std::make_unique<Endpoint>(SerialPort::create_pty_master(115200));
  Endpoint dut(SerialPort::open_device(rig->link.port().path(), 115200));
  rig.reset();  // the rig exits: the slave path disappears
  dut.poll();
  EXPECT_EQ(dut.link.state(), LinkState::kDown);
  EXPECT_EQ(dut.link.stats().hangups, 1U);
  EXPECT_FALSE(dut.link.port().is_open()) << "a dead device fd is closed";

  const auto start = std::chrono::steady_clock::now();
  const uint64_t reads_before = dut.link.stats().read_calls;
  for (int i = 0; i < 1000; ++i) dut.poll();
  const auto elapsed_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                              std::chrono::steady_clock::now() - start)
                              .count();
  // Reopen attempts are rate-limited by time, so bound them by the time that really passed.
  const auto max_attempts = static_cast<uint64_t>(elapsed_ms / 500 + 1);
  EXPECT_LE(dut.link.stats().reopen_attempts, max_attempts);
  EXPECT_LE(dut.link.stats().read_calls - reads_before, max_attempts);
  EXPECT_EQ(dut.link.stats().hangups, 1U);
  EXPECT_EQ(dut.link.state(), LinkState::kDown);
}

// A symlink the rig owns (--pty-link): the DUT side reopens it, and reaches the new rig once the
// symlink points at the restarted rig's pty.
TEST(FramedLink, DeviceSideReconnectsThroughTheRigsSymlink) {
  const std::string link_path = hil::test::make_temp_dir() + "/dut.tty";
  auto rig = std::make_unique<Endpoint>(SerialPort::create_pty_master(115200));
  ASSERT_EQ(::symlink(rig->link.port().path().c_str(), link_path.c_str()), 0);
  Endpoint dut(SerialPort::open_device(link_path, 115200));
  EXPECT_FALSE(dut.link.port().is_direct_pty_slave());
  ASSERT_TRUE(rig->link.send(sensor(1)));
  ASSERT_TRUE(pump_until({&dut}, [&] { return dut.rx.size() == 1; }));
  rig.reset();
  ::unlink(link_path.c_str());  // the rig removes its symlink when it exits
  ASSERT_TRUE(pump_until({&dut}, [&] { return dut.link.state() == LinkState::kDown; }));
  // The restarted rig: a new pty (any number) and the symlink again.
  auto new_rig = std::make_unique<Endpoint>(SerialPort::create_pty_master(115200));
  ASSERT_EQ(::symlink(new_rig->link.port().path().c_str(), link_path.c_str()), 0);
  ASSERT_TRUE(pump_until({&dut}, [&] { return dut.link.state() == LinkState::kUp; }));
  EXPECT_EQ(dut.link.stats().reconnects, 1U);
  EXPECT_GE(dut.link.stats().reopen_attempts, 1U);
  ASSERT_TRUE(new_rig->link.send(sensor(2)));
  ASSERT_TRUE(dut.link.send(actuator(1, 2)));
  ASSERT_TRUE(pump_until({&dut, new_rig.get()},
                         [&] { return dut.rx.size() == 2 && new_rig->rx.size() == 1; }));
  EXPECT_EQ(dut.rx[1], Frame(sensor(2)));
  EXPECT_EQ(new_rig->rx[0], Frame(actuator(1, 2)));
  // The device was reopened with the same settings.
  termios t{};
  ASSERT_EQ(::tcgetattr(dut.link.port().fd(), &t), 0);
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B115200));
  ::unlink(link_path.c_str());
}

// Opened as /dev/pts/N: when that rig goes, the number is free and the next pty on the machine
// (another rig's, e.g. a parallel test) gets it. The DUT side must not reconnect to it.
TEST(FramedLink, DeviceSideNeverReopensADirectPtySlavePath) {
  auto rig = std::make_unique<Endpoint>(SerialPort::create_pty_master(115200));
  const std::string path = rig->link.port().path();
  Endpoint dut(SerialPort::open_device(path, 115200));
  EXPECT_TRUE(dut.link.port().is_direct_pty_slave());
  rig.reset();
  ASSERT_TRUE(pump_until({&dut}, [&] { return dut.link.state() == LinkState::kDown; }));
  // Hold masters until one gets the same number back (the lowest free index is reused).
  std::vector<SerialPort> others;
  std::unique_ptr<Endpoint> stranger;
  for (int i = 0; i < 16 && !stranger; ++i) {
    SerialPort m = SerialPort::create_pty_master(115200);
    if (m.path() == path) {
      stranger = std::make_unique<Endpoint>(std::move(m));
    } else {
      others.push_back(std::move(m));
    }
  }
  if (!stranger) GTEST_SKIP() << path << " was taken by another process";
  // Longer than several reopen slots (500 ms each).
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
  while (std::chrono::steady_clock::now() < until) {
    dut.poll();
    stranger->poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(dut.link.state(), LinkState::kDown);
  EXPECT_EQ(dut.link.stats().reconnects, 0U);
  EXPECT_FALSE(dut.link.send(actuator(1, 1)));
  stranger->poll();
  EXPECT_TRUE(stranger->rx.empty()) << "the stranger received frames from a stale DUT";
}

}  // namespace
}  // namespace hil::link
