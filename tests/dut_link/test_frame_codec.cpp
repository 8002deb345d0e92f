#include "hil/link/frame_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "link_test_util.hpp"

namespace hil::link {
namespace {

using test::Bytes;

Frame round_trip(const Frame& f) {
  const Bytes wire = test::encode(f);
  EXPECT_GT(wire.size(), 0U);
  EXPECT_LE(wire.size(), kMaxEncodedFrameSize);
  FrameDecoder decoder;
  const auto frames = test::decode_all(wire, decoder);
  EXPECT_EQ(frames.size(), 1U);
  EXPECT_EQ(decoder.stats().errors(), 0U);
  return frames.empty() ? Frame{} : frames.front();
}

SensorFrame sensor(uint32_t seq, int64_t t_ns, std::initializer_list<int32_t> counts) {
  SensorFrame s;
  s.seq = seq;
  s.rig_time_ns = t_ns;
  s.channel_count = static_cast<uint8_t>(counts.size());
  std::copy(counts.begin(), counts.end(), s.counts.begin());
  return s;
}

ActuatorFrame actuator(uint32_t dut_seq, uint32_t sensor_seq, std::initializer_list<int16_t> d) {
  ActuatorFrame a;
  a.dut_seq = dut_seq;
  a.sensor_seq = sensor_seq;
  a.channel_count = static_cast<uint8_t>(d.size());
  std::copy(d.begin(), d.end(), a.duty_q15.begin());
  return a;
}

constexpr int32_t kI32Min = std::numeric_limits<int32_t>::min();
constexpr int32_t kI32Max = std::numeric_limits<int32_t>::max();
constexpr uint32_t kU32Max = std::numeric_limits<uint32_t>::max();

TEST(FrameCodec, SizesAreConsistent) {
  // v2: 12 channels; type + 13 + 4 * 12 + CRC = 64 raw, + COBS code byte + 2 delimiters.
  EXPECT_EQ(kMaxRawFrameSize, 64U);
  EXPECT_EQ(kMaxEncodedFrameSize, 67U);
  EXPECT_EQ(kMinEncodedFrameSize, 17U);
  EXPECT_EQ(test::encode(sensor(1, 2, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12})).size(),
            kMaxEncodedFrameSize);
  // The smallest frame is a one-channel actuator frame; a heartbeat (15-byte payload) is 21.
  EXPECT_EQ(test::encode(actuator(1, 2, {3})).size(), kMinEncodedFrameSize);
  Heartbeat hb;
  EXPECT_EQ(test::encode(hb).size(), 21U);
}

TEST(FrameCodec, SensorRoundTripBoundaryValues) {
  const std::vector<SensorFrame> cases = {
      sensor(0, 0, {0}),
      sensor(kU32Max, std::numeric_limits<int64_t>::max(), {kI32Max, kI32Min, -1, 0}),
      sensor(3, 4, {kI32Max, kI32Min, -1, 0, 1, 2, 3, 4, 5, 6, 7, kI32Min}),  // all 12
      sensor(kU32Max - 1, std::numeric_limits<int64_t>::min(), {kI32Min}),
      sensor(0x01020304, -1, {kI32Max, kI32Min}),
      sensor(7, 1'700'000'000'123'456'789, {0, 0, 0}),  // zero counts: COBS must stuff them
  };
  for (const auto& s : cases) EXPECT_EQ(round_trip(s), Frame(s));
}

TEST(FrameCodec, ActuatorRoundTripBoundaryValues) {
  const std::vector<ActuatorFrame> cases = {
      actuator(0, 0, {0}),
      actuator(kU32Max, kU32Max, {32767, -32767, 0, 1}),
      actuator(1, kU32Max, {-1}),
      actuator(0x80000000U, 0x7FFFFFFFU, {-32767, 32767, -32767}),
      actuator(5, 6, {1, -2, 3, -4, 5, -6, 7, -8, 32767, -32767, 0, 12}),  // all 12
  };
  for (const auto& a : cases) EXPECT_EQ(round_trip(a), Frame(a));
}

TEST(FrameCodec, HeartbeatRoundTrip) {
  Heartbeat rig;
  rig.role = Role::kRig;
  rig.seq = kU32Max;
  rig.uptime_ms = 0;
  Heartbeat dut;
  dut.role = Role::kDut;
  dut.seq = 0;
  dut.uptime_ms = kU32Max;
  dut.plant_id = PlantId::kTwoWheeledRobot;
  dut.port_table_hash = 0xFEDCBA98;
  EXPECT_EQ(round_trip(rig), Frame(rig));
  EXPECT_EQ(round_trip(dut), Frame(dut));
  // Undeclared (0) and undefined plant ids are carried as they are: the receiver judges them.
  Heartbeat odd = dut;
  odd.plant_id = static_cast<PlantId>(0xFF);
  odd.port_table_hash = kU32Max;
  EXPECT_EQ(round_trip(odd), Frame(odd));
  EXPECT_EQ(Heartbeat{}.plant_id, PlantId::kUndeclared);
  EXPECT_EQ(Heartbeat{}.port_table_hash, 0U);
}

TEST(FrameCodec, SeqWrapsAcrossFrames) {
  FrameDecoder decoder;
  test::Collector got;
  for (uint32_t seq : {kU32Max - 1, kU32Max, 0U, 1U}) {
    decoder.feed(test::encode(sensor(seq, 0, {1})), got);
  }
  ASSERT_EQ(got.frames.size(), 4U);
  const uint32_t expected[] = {kU32Max - 1, kU32Max, 0U, 1U};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(std::get<SensorFrame>(got.frames[i]).seq, expected[i]);
  }
  // Modular difference is what a receiver uses for gap detection.
  EXPECT_EQ(std::get<SensorFrame>(got.frames[2]).seq - std::get<SensorFrame>(got.frames[1]).seq,
            1U);
}

TEST(FrameCodec, ChannelsBeyondCountAreNotSent) {
  SensorFrame s = sensor(5, 6, {10, 20});
  s.counts[2] = 99;
  s.counts[3] = -99;
  const auto decoded = std::get<SensorFrame>(round_trip(s));
  EXPECT_EQ(decoded.channel_count, 2);
  EXPECT_EQ(decoded.counts[1], 20);
  EXPECT_EQ(decoded.counts[2], 0);
  EXPECT_EQ(decoded.counts[3], 0);
  EXPECT_EQ(test::encode(s), test::encode(sensor(5, 6, {10, 20})));
}

TEST(FrameCodec, InvalidChannelCountIsNotEncoded) {
  Bytes out(kMaxEncodedFrameSize);
  SensorFrame s;
  s.channel_count = 0;
  EXPECT_EQ(encode_frame(s, out), 0U);
  s.channel_count = kMaxChannels + 1;
  EXPECT_EQ(encode_frame(s, out), 0U);
  ActuatorFrame a;
  a.channel_count = 0;
  EXPECT_EQ(encode_frame(a, out), 0U);
  a.channel_count = 200;
  EXPECT_EQ(encode_frame(a, out), 0U);
  Heartbeat h;
  h.role = static_cast<Role>(2);
  EXPECT_EQ(encode_frame(h, out), 0U);
}

TEST(FrameCodec, HeartbeatVersionIsSentAsGiven) {
  Heartbeat h;
  h.protocol_version = 9;
  const Bytes wire = test::encode(h);
  ASSERT_FALSE(wire.empty());
  FrameDecoder decoder;
  EXPECT_TRUE(test::decode_all(wire, decoder).empty());
  EXPECT_EQ(decoder.stats().version_errors, 1U);
}

TEST(FrameCodec, Version1HeartbeatIsAVersionError) {
  // A v1 peer's heartbeat: version 1, role, seq, uptime_ms (10-byte payload), valid CRC.
  Bytes body{0x03, 0x01, 0x01};
  test::put_le(body, 7, 4);
  test::put_le(body, 8, 4);
  FrameDecoder decoder;
  EXPECT_TRUE(test::decode_all(test::wire(test::with_crc(body)), decoder).empty());
  EXPECT_EQ(decoder.stats().version_errors, 1U);
  EXPECT_EQ(decoder.stats().errors(), 1U);
}

TEST(FrameCodec, TooSmallOutputReturnsZero) {
  const Frame f = sensor(1, 2, {3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14});
  const std::size_t needed = test::encode(f).size();
  for (std::size_t size = 0; size < needed; ++size) {
    Bytes out(size);
    EXPECT_EQ(encode_frame(f, out), 0U) << size;
  }
  Bytes exact(needed);
  EXPECT_EQ(encode_frame(f, exact), needed);
}

TEST(FrameCodec, WireLayoutIsLittleEndianWithCrcAndDelimiters) {
  const SensorFrame s = sensor(0x04030201, 0x0C0B0A0908070605, {0x11223344, -2});
  Bytes body{0x01, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A,
             0x0B, 0x0C, 0x02, 0x44, 0x33, 0x22, 0x11, 0xFE, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(test::encode(s), test::wire(test::with_crc(body)));

  const ActuatorFrame a = actuator(0x0A0B0C0D, 0x01020304, {-32767, 0x1234});
  Bytes abody{0x02, 0x0D, 0x0C, 0x0B, 0x0A, 0x04, 0x03, 0x02, 0x01, 0x02, 0x01, 0x80, 0x34, 0x12};
  EXPECT_EQ(test::encode(a), test::wire(test::with_crc(abody)));

  Heartbeat h;
  h.role = Role::kDut;
  h.seq = 0x11121314;
  h.uptime_ms = 0x21222324;
  h.plant_id = PlantId::kCartPendulum;
  h.port_table_hash = 0x31323334;
  Bytes hbody{0x03, 0x02, 0x01, 0x14, 0x13, 0x12, 0x11, 0x24,
              0x23, 0x22, 0x21, 0x02, 0x34, 0x33, 0x32, 0x31};
  EXPECT_EQ(test::encode(h), test::wire(test::with_crc(hbody)));
}

// The worked examples in docs/protocol.md (computed with an independent Python reference:
// binascii.crc_hqx + a textbook COBS); keep both in sync.
TEST(FrameCodec, DocumentedExampleBytes) {
  const Bytes expected_sensor{0x00, 0x04, 0x01, 0xE8, 0x03, 0x01, 0x01, 0x04, 0xCA,
                              0x9A, 0x3B, 0x01, 0x01, 0x01, 0x06, 0x02, 0xFF, 0xFF,
                              0xFF, 0xFF, 0x02, 0x01, 0x01, 0x03, 0xD6, 0x15, 0x00};
  EXPECT_EQ(test::encode(sensor(1000, 1'000'000'000, {-1, 256})), expected_sensor);

  const Bytes expected_actuator{0x00, 0x03, 0x02, 0x07, 0x01, 0x01, 0x03, 0xE8, 0x03,
                                0x01, 0x02, 0x01, 0x03, 0xC0, 0x7C, 0x01, 0x00};
  EXPECT_EQ(test::encode(actuator(7, 1000, {-16384})), expected_actuator);

  const Bytes expected_heartbeat{0x00, 0x03, 0x03, 0x02, 0x02, 0x2A, 0x01, 0x01, 0x03, 0x88, 0x13,
                                 0x01, 0x08, 0x01, 0x78, 0x56, 0x34, 0x12, 0x4D, 0x7A, 0x00};
  Heartbeat hb;
  hb.role = Role::kRig;
  hb.seq = 42;
  hb.uptime_ms = 5000;
  hb.plant_id = PlantId::kReactionWheelPendulum;
  hb.port_table_hash = 0x12345678;
  EXPECT_EQ(test::encode(hb), expected_heartbeat);
}

TEST(FrameCodec, NegativeFullScaleDutyIsSentAndReceivedAsMinus32767) {
  const ActuatorFrame a = actuator(1, 2, {-32768});
  EXPECT_EQ(std::get<ActuatorFrame>(round_trip(a)).duty_q15[0], -32767);
  // A peer that sends -32768 anyway is accepted and normalised.
  Bytes body{0x02};
  test::put_le(body, 1, 4);
  test::put_le(body, 2, 4);
  body.push_back(1);
  test::put_le(body, 0x8000, 2);
  FrameDecoder decoder;
  const auto frames = test::decode_all(test::wire(test::with_crc(body)), decoder);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(std::get<ActuatorFrame>(frames[0]).duty_q15[0], -32767);
}

TEST(Duty, ToQ15ClampsAndRounds) {
  EXPECT_EQ(duty_to_q15(0.0), 0);
  EXPECT_EQ(duty_to_q15(1.0), 32767);
  EXPECT_EQ(duty_to_q15(-1.0), -32767);
  EXPECT_EQ(duty_to_q15(1.5), 32767);
  EXPECT_EQ(duty_to_q15(-7.0), -32767);
  EXPECT_EQ(duty_to_q15(std::numeric_limits<double>::infinity()), 32767);
  EXPECT_EQ(duty_to_q15(-std::numeric_limits<double>::infinity()), -32767);
  EXPECT_EQ(duty_to_q15(std::nan("")), 0);
  EXPECT_EQ(duty_to_q15(0.5), 16384);  // 16383.5 rounds away from zero
  EXPECT_EQ(duty_to_q15(-0.5), -16384);
  EXPECT_EQ(duty_to_q15(1.0 / 32767.0), 1);
  EXPECT_EQ(duty_to_q15(0.4 / 32767.0), 0);
  EXPECT_EQ(duty_to_q15(0.6 / 32767.0), 1);
}

TEST(Duty, FromQ15) {
  EXPECT_EQ(duty_from_q15(0), 0.0);
  EXPECT_EQ(duty_from_q15(32767), 1.0);
  EXPECT_EQ(duty_from_q15(-32767), -1.0);
  EXPECT_EQ(duty_from_q15(-32768), -1.0);
  EXPECT_NEAR(duty_from_q15(16384), 0.5, 1.0 / 32767);
}

TEST(Duty, RoundTripErrorIsAtMostHalfAStep) {
  for (int i = -1000; i <= 1000; ++i) {
    const double duty = i / 1000.0;
    EXPECT_LE(std::abs(duty_from_q15(duty_to_q15(duty)) - duty), 0.5 / 32767 + 1e-12) << duty;
  }
  for (int q = -32767; q <= 32767; ++q) {
    EXPECT_EQ(duty_to_q15(duty_from_q15(static_cast<int16_t>(q))), q);
  }
}

}  // namespace
}  // namespace hil::link
