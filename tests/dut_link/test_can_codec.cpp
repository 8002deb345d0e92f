// CAN mapping codec (can_codec.hpp) on the host: no socket needed.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "hil/link/can_codec.hpp"
#include "hil/link/frame_visit.hpp"

namespace {

using namespace hil::link;

using Messages = std::array<CanMessage, kMaxCanMessagesPerFrame>;

SensorFrame sensor(uint32_t seq, uint8_t n) {
  SensorFrame s;
  s.seq = seq;
  s.rig_time_ns = 1'234'567'890'123;
  s.channel_count = n;
  s.counts = {-1, 256, 2147483647, -2147483647 - 1};
  for (std::size_t i = n; i < kMaxChannels; ++i) s.counts[i] = 0;
  return s;
}

ActuatorFrame actuator(uint32_t dut_seq, uint32_t sensor_seq, uint8_t n) {
  ActuatorFrame a;
  a.dut_seq = dut_seq;
  a.sensor_seq = sensor_seq;
  a.channel_count = n;
  a.duty_q15 = {-16384, 32767, -32767, 1};
  for (std::size_t i = n; i < kMaxChannels; ++i) a.duty_q15[i] = 0;
  return a;
}

// Feeds every message; returns the frames delivered.
std::vector<Frame> feed_all(CanDecoder& d, std::span<const CanMessage> msgs) {
  std::vector<Frame> out;
  for (const auto& m : msgs) {
    Frame f;
    if (d.feed(m, f)) out.push_back(f);
  }
  return out;
}

Frame roundtrip(const Frame& f, CanFormat format, uint32_t base = kCanIdBaseDefault) {
  Messages msgs;
  const std::size_t n = encode_can(f, {base, format}, msgs);
  EXPECT_EQ(n, can_messages_for(f, format));
  CanDecoder d(base);
  const auto frames = feed_all(d, std::span<const CanMessage>(msgs.data(), n));
  EXPECT_EQ(frames.size(), 1u);
  EXPECT_EQ(d.stats().errors(), 0u);
  return frames.empty() ? Frame{} : frames[0];
}

TEST(CanCodec, ClassicSensorIsOneMessagePerChannelHighestFirst) {
  Messages msgs;
  ASSERT_EQ(encode_can(sensor(1000, 2), {0x100, CanFormat::kClassic}, msgs), 2u);
  EXPECT_EQ(msgs[0].id, 0x101u);
  EXPECT_EQ(msgs[1].id, 0x100u);
  const std::array<uint8_t, 8> ch1{0xE8, 0x03, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00};
  const std::array<uint8_t, 8> ch0{0xE8, 0x03, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0xFF};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(msgs[0].data[i], ch1[i]) << i;
    EXPECT_EQ(msgs[1].data[i], ch0[i]) << i;
  }
  EXPECT_EQ(msgs[0].len, 8u);
  EXPECT_FALSE(msgs[0].fd);
}

TEST(CanCodec, ClassicActuatorAndHeartbeatBytes) {
  Messages msgs;
  ASSERT_EQ(encode_can(actuator(0x12345, 1000, 1), {0x100, CanFormat::kClassic}, msgs), 1u);
  EXPECT_EQ(msgs[0].id, 0x10Cu);
  const std::array<uint8_t, 8> a{0xE8, 0x03, 0x00, 0x00, 0x00, 0xC0, 0x45, 0x23};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(msgs[0].data[i], a[i]) << i;

  Heartbeat h;
  h.role = Role::kDut;
  h.seq = 0x1002A;
  h.uptime_ms = 5000;
  h.plant_id = PlantId::kTwoWheeledRobot;
  h.port_table_hash = 0x11223344;
  // Two messages: the extension (seq low 16 bits, plant id, 0, hash) first, then the main one.
  ASSERT_EQ(encode_can(h, {0x100, CanFormat::kClassic}, msgs), 2u);
  EXPECT_EQ(msgs[0].id, 0x11Bu);
  EXPECT_EQ(msgs[1].id, 0x119u);
  const std::array<uint8_t, 8> ext{0x2A, 0x00, 0x03, 0x00, 0x44, 0x33, 0x22, 0x11};
  const std::array<uint8_t, 8> hb{0x02, 0x01, 0x2A, 0x00, 0x88, 0x13, 0x00, 0x00};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(msgs[0].data[i], ext[i]) << i;
    EXPECT_EQ(msgs[1].data[i], hb[i]) << i;
  }
  EXPECT_EQ(msgs[0].len, 8u);
  EXPECT_EQ(msgs[1].len, 8u);
  h.role = Role::kRig;
  ASSERT_EQ(encode_can(h, {0x100, CanFormat::kClassic}, msgs), 2u);
  EXPECT_EQ(msgs[0].id, 0x11Au);
  EXPECT_EQ(msgs[1].id, 0x118u);
}

TEST(CanCodec, FdLayoutIsTheSerialPayloadPadded) {
  Messages msgs;
  ASSERT_EQ(encode_can(sensor(1000, 2), {0x100, CanFormat::kFd}, msgs), 1u);
  EXPECT_TRUE(msgs[0].fd);
  EXPECT_EQ(msgs[0].id, 0x100u);
  EXPECT_EQ(msgs[0].len, 24u);  // 13 + 8 = 21 -> 24
  // Same bytes as the serial raw frame of docs/protocol.md section 6 after the type byte.
  const std::array<uint8_t, 21> p{0xE8, 0x03, 0,    0,    0x00, 0xCA, 0x9A, 0x3B, 0,    0,   0,
                                  0,    0x02, 0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0x01, 0x00, 0x00};
  SensorFrame s = sensor(1000, 2);
  s.rig_time_ns = 1'000'000'000;
  ASSERT_EQ(encode_can(s, {0x100, CanFormat::kFd}, msgs), 1u);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(msgs[0].data[i], p[i]) << i;
  for (std::size_t i = p.size(); i < 24; ++i) EXPECT_EQ(msgs[0].data[i], 0) << i;
  ASSERT_EQ(encode_can(actuator(7, 1000, 1), {0x100, CanFormat::kFd}, msgs), 1u);
  EXPECT_EQ(msgs[0].len, 12u);
  EXPECT_EQ(msgs[0].id, 0x10Cu);
  ASSERT_EQ(encode_can(sensor(1, kMaxChannels), {0x100, CanFormat::kFd}, msgs), 1u);
  EXPECT_EQ(msgs[0].len, 64u);  // 13 + 48 = 61 -> 64
  ASSERT_EQ(encode_can(actuator(7, 1000, kMaxChannels), {0x100, CanFormat::kFd}, msgs), 1u);
  EXPECT_EQ(msgs[0].len, 48u);  // 9 + 24 = 33 -> 48
  Heartbeat h;
  h.plant_id = PlantId::kCartPendulum;
  h.port_table_hash = 0xA1B2C3D4;
  ASSERT_EQ(encode_can(h, {0x100, CanFormat::kFd}, msgs), 1u);
  EXPECT_EQ(msgs[0].len, 16u);  // 15 -> 16
  EXPECT_EQ(msgs[0].id, 0x118u);
  EXPECT_EQ(msgs[0].data[10], 2u);
  EXPECT_EQ(msgs[0].data[11], 0xD4u);
  EXPECT_EQ(msgs[0].data[14], 0xA1u);
  EXPECT_EQ(msgs[0].data[15], 0u);
}

TEST(CanCodec, RoundTripsEveryChannelCountBothFormats) {
  for (const auto format : {CanFormat::kClassic, CanFormat::kFd}) {
    for (uint8_t n = 1; n <= kMaxChannels; ++n) {
      SensorFrame s = sensor(0xFFFFFFF0u + n, n);
      const Frame got = roundtrip(s, format, 0x7E0);
      if (format == CanFormat::kClassic) s.rig_time_ns = 0;  // not carried on classic CAN
      EXPECT_EQ(std::get<SensorFrame>(got), s) << int(n);
      const ActuatorFrame a = actuator(1234, 0xFFFFFFFFu, n);
      EXPECT_EQ(std::get<ActuatorFrame>(roundtrip(a, format, 0)), a) << int(n);
    }
    Heartbeat h;
    h.role = Role::kDut;
    h.seq = 77;
    h.uptime_ms = 0xFFFFFFFFu;
    h.plant_id = static_cast<PlantId>(0xEE);  // carried whatever it is
    h.port_table_hash = 0x89ABCDEF;
    EXPECT_EQ(std::get<Heartbeat>(roundtrip(h, format)), h);
    h.role = Role::kRig;
    h.plant_id = PlantId::kUndeclared;
    h.port_table_hash = 0;
    EXPECT_EQ(std::get<Heartbeat>(roundtrip(h, format)), h);
  }
}

TEST(CanCodec, SixteenBitCountersAreExtendedAcrossWrap) {
  CanDecoder d;
  Messages msgs;
  uint32_t seq = 0xFFF0;
  for (int i = 0; i < 100; ++i, seq += 3) {
    ASSERT_EQ(encode_can(actuator(seq, 5, 1), {kCanIdBaseDefault, CanFormat::kClassic}, msgs), 1u);
    Frame f;
    ASSERT_TRUE(d.feed(msgs[0], f));
    EXPECT_EQ(std::get<ActuatorFrame>(f).dut_seq, seq);
  }
}

TEST(CanCodec, MinusFullScaleDutyIsSentAndDeliveredAsMinus32767) {
  ActuatorFrame a = actuator(1, 2, 1);
  a.duty_q15[0] = -32768;
  EXPECT_EQ(std::get<ActuatorFrame>(roundtrip(a, CanFormat::kClassic)).duty_q15[0], -32767);
  CanMessage m;
  m.id = 0x10C;
  m.len = 8;
  m.data[5] = 0x80;  // raw -32768 from a foreign encoder
  CanDecoder d;
  Frame f;
  ASSERT_TRUE(d.feed(m, f));
  EXPECT_EQ(std::get<ActuatorFrame>(f).duty_q15[0], -32767);
}

TEST(CanCodec, RejectsInvalidFramesAndBases) {
  Messages msgs;
  EXPECT_EQ(encode_can(sensor(1, 0), {}, msgs), 0u);
  EXPECT_EQ(encode_can(sensor(1, kMaxChannels + 1), {}, msgs), 0u);
  Heartbeat h;
  h.role = static_cast<Role>(7);
  EXPECT_EQ(encode_can(h, {}, msgs), 0u);
  EXPECT_EQ(encode_can(sensor(1, 2), {0x101, CanFormat::kClassic}, msgs), 0u);
  EXPECT_EQ(encode_can(sensor(1, 2), {0x110, CanFormat::kClassic}, msgs), 0u);  // not /32
  EXPECT_EQ(encode_can(sensor(1, 2), {0x800, CanFormat::kClassic}, msgs), 0u);
  EXPECT_TRUE(valid_can_id_base(0x7E0));
  EXPECT_TRUE(valid_can_id_base(0));
  EXPECT_FALSE(valid_can_id_base(0x7F0));
  EXPECT_FALSE(valid_can_id_base(0x7F8));
}

// Each kind of bad message counts exactly one error in its own counter and delivers nothing.
TEST(CanCodec, EachBadMessageCountsOnceInItsCounter) {
  struct Case {
    const char* what;
    CanMessage m;
    uint64_t CanDecodeStats::*counter;
  };
  const auto msg = [](uint32_t id, uint8_t len, std::initializer_list<uint8_t> bytes) {
    CanMessage m;
    m.id = id;
    m.len = len;
    m.fd = len > 8;
    std::size_t i = 0;
    for (const uint8_t b : bytes) m.data[i++] = b;
    return m;
  };
  const std::vector<Case> cases{
      {"reserved slot", msg(0x11C, 8, {}), &CanDecodeStats::unknown_id},
      {"last reserved slot", msg(0x11F, 8, {}), &CanDecodeStats::unknown_id},
      {"outside the block", msg(0x120, 8, {}), &CanDecodeStats::unknown_id},
      {"below the block", msg(0x0FF, 8, {}), &CanDecodeStats::unknown_id},
      {"short sensor", msg(0x100, 4, {}), &CanDecodeStats::length_errors},
      {"FD length on channel 1", msg(0x101, 24, {}), &CanDecodeStats::length_errors},
      {"FD sensor, n = 0", msg(0x100, 24, {}), &CanDecodeStats::length_errors},
      {"FD sensor, n = 2 in 32 bytes", msg(0x100, 32, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2}),
       &CanDecodeStats::length_errors},
      {"FD sensor, padding",
       msg(0x100, 24, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xAA}),
       &CanDecodeStats::value_errors},
      {"FD sensor, n = 13", msg(0x100, 64, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 13}),
       &CanDecodeStats::length_errors},
      {"short actuator", msg(0x10C, 7, {}), &CanDecodeStats::length_errors},
      {"FD actuator, n = 13", msg(0x10C, 48, {0, 0, 0, 0, 0, 0, 0, 0, 13}),
       &CanDecodeStats::length_errors},
      {"heartbeat, empty", msg(0x118, 0, {}), &CanDecodeStats::length_errors},
      {"v1 classic heartbeat", msg(0x118, 8, {1, 0}), &CanDecodeStats::version_errors},
      {"v1 FD heartbeat", msg(0x119, 12, {1, 1}), &CanDecodeStats::version_errors},
      {"heartbeat, version 3, other size", msg(0x118, 5, {3}), &CanDecodeStats::version_errors},
      {"heartbeat, 6 bytes", msg(0x118, 6, {2, 0}), &CanDecodeStats::length_errors},
      {"FD heartbeat, 12 bytes", msg(0x118, 12, {2, 0}), &CanDecodeStats::length_errors},
      {"rig heartbeat, role DUT", msg(0x118, 8, {2, 1}), &CanDecodeStats::value_errors},
      {"DUT heartbeat, role rig", msg(0x119, 8, {2, 0}), &CanDecodeStats::value_errors},
      {"FD heartbeat, padding", msg(0x118, 16, {2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1}),
       &CanDecodeStats::value_errors},
      {"classic heartbeat without its extension", msg(0x118, 8, {2, 0}),
       &CanDecodeStats::incomplete},
      {"heartbeat extension, 6 bytes", msg(0x11A, 6, {}), &CanDecodeStats::length_errors},
      {"heartbeat extension, byte 3 not 0", msg(0x11B, 8, {0, 0, 0, 1}),
       &CanDecodeStats::value_errors},
  };
  for (const auto& c : cases) {
    CanDecoder d(0x100);
    Frame f;
    EXPECT_FALSE(d.feed(c.m, f)) << c.what;
    EXPECT_EQ(d.stats().*(c.counter), 1u) << c.what;
    EXPECT_EQ(d.stats().errors(), 1u) << c.what;
    EXPECT_EQ(d.stats().messages_in, 1u) << c.what;
  }
}

TEST(CanCodec, HeartbeatExtensionMustMatchItsMainMessage) {
  Messages msgs;
  CanDecoder d;
  Heartbeat h;
  h.role = Role::kDut;
  h.seq = 10;
  h.plant_id = PlantId::kReactionWheelPendulum;
  h.port_table_hash = 0xCAFEF00D;
  ASSERT_EQ(encode_can(h, {}, msgs), 2u);
  const CanMessage ext10 = msgs[0];
  h.seq = 11;
  ASSERT_EQ(encode_can(h, {}, msgs), 2u);
  Frame f;
  // Extension of seq 10, then the main message of seq 11 (its own extension lost): both dropped.
  EXPECT_FALSE(d.feed(ext10, f));
  EXPECT_FALSE(d.feed(msgs[1], f));
  EXPECT_EQ(d.stats().incomplete, 2u);
  // An extension replaced by the next one: the first is counted, the pair delivers.
  EXPECT_FALSE(d.feed(ext10, f));
  EXPECT_FALSE(d.feed(msgs[0], f));
  EXPECT_EQ(d.stats().incomplete, 3u);
  ASSERT_TRUE(d.feed(msgs[1], f));
  EXPECT_EQ(std::get<Heartbeat>(f), h);
  // The rig's extension does not complete the DUT's heartbeat.
  h.role = Role::kRig;
  Messages rig;
  ASSERT_EQ(encode_can(h, {}, rig), 2u);
  h.role = Role::kDut;
  ASSERT_EQ(encode_can(h, {}, msgs), 2u);
  EXPECT_FALSE(d.feed(rig[0], f));
  EXPECT_FALSE(d.feed(msgs[1], f));
  EXPECT_EQ(d.stats().incomplete, 4u);
  EXPECT_EQ(d.stats().frames_ok, 1u);
}

TEST(CanCodec, LostOrForeignPartsAreCountedIncomplete) {
  Messages msgs;
  CanDecoder d;
  // Channel 2 of seq 5, then channels 2,1,0 of seq 6: the first part is abandoned.
  ASSERT_EQ(encode_can(sensor(5, 3), {}, msgs), 3u);
  Frame f;
  EXPECT_FALSE(d.feed(msgs[0], f));
  ASSERT_EQ(encode_can(sensor(6, 3), {}, msgs), 3u);
  const auto frames = feed_all(d, std::span<const CanMessage>(msgs.data(), 3));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(std::get<SensorFrame>(frames[0]).seq, 6u);
  EXPECT_EQ(std::get<SensorFrame>(frames[0]).channel_count, 3u);
  EXPECT_EQ(d.stats().incomplete, 1u);
  // Channels 3 and 0 without 1 and 2 (lost in between): both parts counted, nothing delivered.
  ASSERT_EQ(encode_can(sensor(7, 4), {}, msgs), 4u);
  EXPECT_FALSE(d.feed(msgs[0], f));
  EXPECT_FALSE(d.feed(msgs[3], f));
  EXPECT_EQ(d.stats().incomplete, 3u);
  EXPECT_EQ(d.stats().frames_ok, 1u);
}

// Random messages on the block never crash the decoder, and every message is accounted for:
// each one is part of a delivered frame, an error, or (at most 3) a part still being collected.
TEST(CanCodec, RandomMessagesAreAllAccountedFor) {
  std::mt19937 rng(12345);
  CanDecoder d(0x100);
  uint64_t parts_in_frames = 0;
  for (int i = 0; i < 200000; ++i) {
    CanMessage m;
    m.id = 0x0F0 + rng() % 0x40;
    const uint32_t lens[] = {0, 1, 5, 8, 8, 8, 12, 16, 20, 24, 32, 48, 64};
    m.len = static_cast<uint8_t>(lens[rng() % 13]);
    m.fd = m.len > 8;
    for (auto& b : m.data) b = static_cast<uint8_t>(rng() % 4 == 0 ? rng() : 0);
    if (m.len > 12 && rng() % 2 == 0) m.data[12] = static_cast<uint8_t>(1 + rng() % kMaxChannels);
    if (m.len > 8 && rng() % 2 == 0) m.data[8] = static_cast<uint8_t>(1 + rng() % kMaxChannels);
    if (rng() % 2 == 0) m.data[0] = kProtocolVersion;
    Frame f;
    if (d.feed(m, f)) {
      // Messages the frame took: classic one per channel, heartbeat extension + main; FD one.
      const bool classic = m.len == 8;
      parts_in_frames += visit_frame(
          f, Overloaded{
                 [&](const SensorFrame& s) -> uint64_t { return classic ? s.channel_count : 1; },
                 [&](const ActuatorFrame& a) -> uint64_t { return classic ? a.channel_count : 1; },
                 [&](const Heartbeat&) -> uint64_t { return classic ? 2 : 1; },
             });
    }
  }
  const auto& s = d.stats();
  EXPECT_EQ(s.messages_in, 200000u);
  EXPECT_GT(s.frames_ok, 1000u);
  EXPECT_GT(s.unknown_id, 1000u);
  EXPECT_GT(s.length_errors, 1000u);
  const uint64_t accounted = parts_in_frames + s.errors();
  EXPECT_LE(accounted, s.messages_in);
  // Still pending: up to 11 parts per assembly (sensor, actuator) and one extension per role.
  EXPECT_GE(accounted + 2 * (kMaxChannels - 1) + 2, s.messages_in);
}

}  // namespace
