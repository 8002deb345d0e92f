// FirmwareApp, the DUT side of the protocol the Cortex-M images run: what it sends for what it
// receives, and how it survives garbage, CRC errors, a silent rig and stale sensor frames. The
// rig side is played by the codec itself; time is a millisecond counter the test advances.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "hil/fw/firmware_app.hpp"
#include "hil/fw/rwp_lqr_controller.hpp"
#include "hil/link/frame_codec.hpp"
#include "hil/link/frame_visit.hpp"

namespace hil::fw {
namespace {

// The UART's TX side: decodes what the firmware sends; refuses when told to (a full ring).
class CapturingSink final : public ByteSink {
 public:
  bool write(std::span<const uint8_t> bytes) noexcept override {
    if (full) return false;
    decoder_.feed(bytes, [&](const link::Frame& f) {
      link::visit_frame(f, link::Overloaded{
                               [&](const link::ActuatorFrame& a) { actuators.push_back(a); },
                               [](const link::SensorFrame&) {},
                               [&](const link::Heartbeat& h) { heartbeats.push_back(h); },
                           });
    });
    return true;
  }
  std::vector<link::ActuatorFrame> actuators;
  std::vector<link::Heartbeat> heartbeats;
  bool full = false;

 private:
  link::FrameDecoder decoder_;
};

std::vector<uint8_t> wire(const link::Frame& f) {
  std::array<uint8_t, link::kMaxEncodedFrameSize> buf{};
  const std::size_t n = link::encode_frame(f, buf);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

link::SensorFrame sensor(uint32_t seq, int32_t pendulum, int32_t motor) {
  link::SensorFrame s;
  s.seq = seq;
  s.channel_count = 2;
  s.counts[0] = pendulum;
  s.counts[1] = motor;
  return s;
}

link::Heartbeat rig_heartbeat(uint32_t uptime_ms) {
  link::Heartbeat h;
  h.role = link::Role::kRig;
  h.uptime_ms = uptime_ms;
  return h;
}

struct FirmwareAppTest : ::testing::Test {
  RwpLqrController controller{RwpControllerConfig{}};
  CapturingSink sink;
  FirmwareAppConfig cfg = [] {
    FirmwareAppConfig c;
    c.plant_id = link::PlantId::kReactionWheelPendulum;
    c.port_table_hash = 0x51aafa14;
    return c;
  }();
  FirmwareApp app{controller, cfg, sink};
  uint32_t now_ms = 0;

  void feed(const std::vector<uint8_t>& bytes) { app.on_bytes(bytes, now_ms); }
  // One control period of 5 ms with a fresh sensor frame first.
  void period_with_frame(uint32_t seq, int32_t pendulum = 100) {
    feed(wire(sensor(seq, pendulum, 0)));
    now_ms += 5;
    app.on_control_tick(now_ms);
    app.poll(now_ms);
  }
};

TEST_F(FirmwareAppTest, AnswersTheNewestSensorFrameOncePerControlPeriodWithTheControllersDuty) {
  feed(wire(sensor(7, 100, 0)));
  feed(wire(sensor(8, 100, 0)));  // supersedes 7 before the tick
  app.on_control_tick(5);
  ASSERT_EQ(sink.actuators.size(), 1u);
  EXPECT_EQ(sink.actuators[0].sensor_seq, 8u);
  EXPECT_EQ(sink.actuators[0].dut_seq, 0u);
  RwpLqrController reference{RwpControllerConfig{}};
  reference.on_sensor(8, 100, 0);
  EXPECT_EQ(sink.actuators[0].duty_q15[0], link::duty_to_q15(reference.update()));
  EXPECT_EQ(app.counters().superseded, 1u);
  app.on_control_tick(10);  // no new frame: the same codes once more (as hil-fw)
  EXPECT_EQ(sink.actuators.size(), 2u);
}

TEST_F(FirmwareAppTest, SendsTheHeartbeatEvery100msWithThePlantAndPortTable) {
  for (now_ms = 0; now_ms <= 1000; now_ms += 5) app.poll(now_ms);
  ASSERT_EQ(sink.heartbeats.size(), 11u);
  EXPECT_EQ(sink.heartbeats[3].role, link::Role::kDut);
  EXPECT_EQ(sink.heartbeats[3].seq, 3u);
  EXPECT_EQ(sink.heartbeats[3].uptime_ms, 300u);
  EXPECT_EQ(sink.heartbeats[3].plant_id, link::PlantId::kReactionWheelPendulum);
  EXPECT_EQ(sink.heartbeats[3].port_table_hash, 0x51aafa14u);
}

TEST_F(FirmwareAppTest, GarbageAndACrcErrorAreCountedAndTheNextFrameIsAnswered) {
  feed({0x00, 0x13, 0x37, 0xff, 0x42, 0x00, 0x00});  // garbage between delimiters
  std::vector<uint8_t> bad = wire(sensor(1, 100, 0));
  bad[5] ^= 0x10;  // inside the frame, never a delimiter
  feed(bad);
  EXPECT_GE(app.decode_stats().errors(), 2u);
  EXPECT_EQ(app.decode_stats().crc_errors, 1u);
  app.on_control_tick(5);
  EXPECT_TRUE(sink.actuators.empty());  // nothing valid yet
  period_with_frame(2);
  ASSERT_EQ(sink.actuators.size(), 1u);
  EXPECT_EQ(sink.actuators[0].sensor_seq, 2u);
}

TEST_F(FirmwareAppTest, StaleSensorFramesStopTheAnswersAndRestartTheEstimator) {
  period_with_frame(1);
  for (int i = 0; i < 20; ++i) {
    now_ms += 5;
    app.on_control_tick(now_ms);
  }
  // Nine answers on the old codes, then none: the tenth period without a frame restarts.
  EXPECT_EQ(sink.actuators.size(), 1u + 9u);
  EXPECT_EQ(app.counters().stale_sensor, 1u);
  EXPECT_FALSE(controller.has_sensor());
  period_with_frame(2);
  EXPECT_EQ(sink.actuators.back().sensor_seq, 2u);
}

TEST_F(FirmwareAppTest, ASilentRigIsCountedOnceAndItsReturnToo) {
  period_with_frame(1);
  for (int i = 0; i < 500; ++i) {  // 2.5 s without a frame
    now_ms += 5;
    app.on_control_tick(now_ms);
    app.poll(now_ms);
  }
  EXPECT_EQ(app.counters().rig_lost, 1u);
  EXPECT_FALSE(app.rig_present());
  EXPECT_FALSE(controller.has_sensor());
  const std::size_t answers = sink.actuators.size();
  period_with_frame(2);
  period_with_frame(3);
  EXPECT_EQ(app.counters().rig_back, 1u);
  EXPECT_TRUE(app.rig_present());
  EXPECT_EQ(sink.actuators.size(), answers + 2);
  EXPECT_GT(sink.heartbeats.size(), 20u);  // the heartbeat went on while the rig was silent
}

TEST_F(FirmwareAppTest, ARigRestartAndALoopbackAreCounted) {
  feed(wire(rig_heartbeat(5000)));
  feed(wire(rig_heartbeat(5100)));
  feed(wire(rig_heartbeat(40)));  // uptime went back: a new rig
  EXPECT_EQ(app.counters().rig_restarts, 1u);
  link::Heartbeat own = rig_heartbeat(0);
  own.role = link::Role::kDut;
  feed(wire(own));
  EXPECT_EQ(app.counters().looped_back, 1u);
}

TEST_F(FirmwareAppTest, AFullTxRingIsCountedNotBlocked) {
  sink.full = true;
  period_with_frame(1);
  EXPECT_GE(app.counters().sink_full, 1u);
}

TEST(FirmwareAppSensorTrigger, AnswersEveryFrameAtOnceAndIgnoresTheTimer) {
  RwpLqrController controller{RwpControllerConfig{}};
  CapturingSink sink;
  FirmwareAppConfig cfg;
  cfg.sensor_trigger = true;
  FirmwareApp app{controller, cfg, sink};
  for (uint32_t seq = 0; seq < 5; ++seq) app.on_bytes(wire(sensor(seq, 50, 0)), seq);
  app.on_control_tick(10);
  ASSERT_EQ(sink.actuators.size(), 5u);
  for (uint32_t seq = 0; seq < 5; ++seq) EXPECT_EQ(sink.actuators[seq].sensor_seq, seq);
}

}  // namespace
}  // namespace hil::fw
