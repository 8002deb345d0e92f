#include <gtest/gtest.h>

#include "hil/link/frame_codec.hpp"
#include "link_test_util.hpp"

namespace hil::link {
namespace {

using test::Bytes;

SensorFrame some_sensor() {
  SensorFrame s;
  s.seq = 17;
  s.rig_time_ns = 123456789;
  s.channel_count = 2;
  s.counts = {-5, 1 << 20, 0, 0};
  return s;
}

Bytes heartbeat_body(uint8_t version, uint8_t role) {
  Bytes b{0x03, version, role};
  test::put_le(b, 9, 4);
  test::put_le(b, 1000, 4);
  b.push_back(static_cast<uint8_t>(PlantId::kCartPendulum));
  test::put_le(b, 0xA5A5A5A5, 4);
  return b;
}

Bytes sensor_body(uint8_t channel_count, std::size_t counts_sent) {
  Bytes b{0x01};
  test::put_le(b, 1, 4);
  test::put_le(b, 2, 8);
  b.push_back(channel_count);
  for (std::size_t i = 0; i < counts_sent; ++i) test::put_le(b, 100 + i, 4);
  return b;
}

Bytes actuator_body(uint8_t channel_count, std::size_t duties_sent) {
  Bytes b{0x02};
  test::put_le(b, 1, 4);
  test::put_le(b, 2, 4);
  b.push_back(channel_count);
  for (std::size_t i = 0; i < duties_sent; ++i) test::put_le(b, 1000 + i, 2);
  return b;
}

// Feeds `bytes` to a fresh decoder; expects no frame and exactly one error, in `field`.
void expect_single_error(const Bytes& bytes, uint64_t DecodeStats::*field, const char* what) {
  FrameDecoder decoder;
  const auto frames = test::decode_all(bytes, decoder);
  EXPECT_TRUE(frames.empty()) << what;
  EXPECT_EQ(decoder.stats().errors(), 1U) << what;
  EXPECT_EQ(decoder.stats().*field, 1U) << what;
  EXPECT_EQ(decoder.stats().frames_ok, 0U) << what;
  // And the decoder still works afterwards.
  const auto after = test::decode_all(test::encode(some_sensor()), decoder);
  ASSERT_EQ(after.size(), 1U) << what;
  EXPECT_EQ(after[0], Frame(some_sensor())) << what;
}

TEST(FrameDecoder, ValidFramesOfEveryType) {
  FrameDecoder decoder;
  test::Collector got;
  ActuatorFrame a;
  a.dut_seq = 3;
  a.sensor_seq = 17;
  a.channel_count = 1;
  a.duty_q15[0] = -123;
  Heartbeat h;
  h.role = Role::kDut;
  h.seq = 2;
  const std::vector<Frame> sent = {some_sensor(), a, h};
  for (const auto& f : sent) decoder.feed(test::encode(f), got);
  EXPECT_EQ(got.frames, sent);
  EXPECT_EQ(decoder.stats().frames_ok, 3U);
  EXPECT_EQ(decoder.stats().errors(), 0U);
}

TEST(FrameDecoder, ErrorClassification) {
  using S = DecodeStats;
  Bytes bad_crc = test::with_crc(sensor_body(1, 1));
  bad_crc[3] ^= 0x10;
  expect_single_error(test::wire(bad_crc), &S::crc_errors, "crc");
  Bytes swapped_crc = test::with_crc(sensor_body(1, 1));
  std::swap(swapped_crc[swapped_crc.size() - 1], swapped_crc[swapped_crc.size() - 2]);
  expect_single_error(test::wire(swapped_crc), &S::crc_errors, "crc byte order");

  expect_single_error({0x00, 0x05, 0x11, 0x22, 0x00}, &S::cobs_errors, "cobs overrun");
  expect_single_error({0x00, 0x02, 0x00}, &S::cobs_errors, "cobs overrun short");

  expect_single_error({0x00, 0x01, 0x00}, &S::length_errors, "one zero byte");
  expect_single_error(test::wire({0x03, 0x11}), &S::length_errors, "two bytes");
  expect_single_error(test::wire(test::with_crc({})), &S::length_errors, "crc only");
  expect_single_error(test::wire(test::with_crc(sensor_body(0, 0))), &S::length_errors,
                      "sensor 0 channels");
  expect_single_error(test::wire(test::with_crc(sensor_body(kMaxChannels + 1, kMaxChannels))),
                      &S::length_errors, "sensor 13 channels");
  // Thirteen full channels do not fit the largest chunk at all.
  expect_single_error(test::wire(test::with_crc(sensor_body(kMaxChannels + 1, kMaxChannels + 1))),
                      &S::oversize, "sensor 13 channels, all sent");
  expect_single_error(test::wire(test::with_crc(sensor_body(2, 1))), &S::length_errors,
                      "sensor count/length mismatch");
  expect_single_error(test::wire(test::with_crc(sensor_body(2, 3))), &S::length_errors,
                      "sensor trailing bytes");
  Bytes short_sensor = sensor_body(1, 0);
  short_sensor.pop_back();
  expect_single_error(test::wire(test::with_crc(short_sensor)), &S::length_errors,
                      "sensor header cut");
  expect_single_error(test::wire(test::with_crc(actuator_body(0, 0))), &S::length_errors,
                      "actuator 0 channels");
  expect_single_error(test::wire(test::with_crc(actuator_body(3, 4))), &S::length_errors,
                      "actuator mismatch");
  expect_single_error(test::wire(test::with_crc(actuator_body(13, 13))), &S::length_errors,
                      "actuator 13 channels");
  Bytes long_hb = heartbeat_body(kProtocolVersion, 0);
  long_hb.push_back(0x55);
  expect_single_error(test::wire(test::with_crc(long_hb)), &S::length_errors, "heartbeat long");
  expect_single_error(test::wire(test::with_crc({0x03})), &S::length_errors, "heartbeat empty");

  expect_single_error(test::wire(test::with_crc({0x00, 1, 2, 3})), &S::unknown_type, "type 0");
  expect_single_error(test::wire(test::with_crc({0x04, 1, 2, 3})), &S::unknown_type, "type 4");
  expect_single_error(test::wire(test::with_crc({0xFF})), &S::unknown_type, "type ff");

  expect_single_error(test::wire(test::with_crc(heartbeat_body(1, 0))), &S::version_errors,
                      "version 1");
  expect_single_error(test::wire(test::with_crc(heartbeat_body(0, 1))), &S::version_errors,
                      "version 0");
  Bytes v3_longer = heartbeat_body(3, 0);
  v3_longer.insert(v3_longer.end(), {1, 2, 3, 4});
  expect_single_error(test::wire(test::with_crc(v3_longer)), &S::version_errors,
                      "version 3, other size");

  expect_single_error(test::wire(test::with_crc(heartbeat_body(kProtocolVersion, 2))),
                      &S::value_errors, "role 2");

  expect_single_error(Bytes(kMaxEncodedChunkSize + 1, 0x42), &S::oversize, "oversize");
}

TEST(FrameDecoder, ChunkOfMaximumLengthIsNotOversize) {
  Bytes chunk(kMaxEncodedChunkSize, 0x42);
  chunk.insert(chunk.begin(), 0x00);
  chunk.push_back(0x00);
  FrameDecoder decoder;
  test::decode_all(chunk, decoder);
  EXPECT_EQ(decoder.stats().oversize, 0U);
  EXPECT_EQ(decoder.stats().errors(), 1U);
}

TEST(FrameDecoder, EmptyChunksAreIgnored) {
  FrameDecoder decoder;
  const auto frames = test::decode_all(Bytes(100, 0x00), decoder);
  EXPECT_TRUE(frames.empty());
  EXPECT_EQ(decoder.stats().errors(), 0U);
  EXPECT_EQ(decoder.stats().bytes_in, 100U);
}

TEST(FrameDecoder, LongRunWithoutDelimiterCountsOneOversizeAndRecovers) {
  FrameDecoder decoder;
  test::Collector got;
  Bytes run(10'000);
  for (std::size_t i = 0; i < run.size(); ++i) run[i] = static_cast<uint8_t>(1 + i % 255);
  // Delivered in pieces: the count must not depend on how the run arrives.
  for (std::size_t off = 0; off < run.size(); off += 333) {
    decoder.feed(
        std::span<const uint8_t>(run).subspan(off, std::min<std::size_t>(333, run.size() - off)),
        got);
  }
  EXPECT_EQ(decoder.stats().oversize, 1U);
  EXPECT_EQ(decoder.stats().errors(), 1U);
  // The next frame's leading delimiter ends the run; the frame is decoded.
  decoder.feed(test::encode(some_sensor()), got);
  ASSERT_EQ(got.frames.size(), 1U);
  EXPECT_EQ(got.frames[0], Frame(some_sensor()));
  EXPECT_EQ(decoder.stats().errors(), 1U);
}

TEST(FrameDecoder, TruncatedFrameIsTerminatedByNextLeadingDelimiter) {
  const Bytes full = test::encode(some_sensor());
  for (std::size_t cut = 2; cut + 1 < full.size(); ++cut) {  // keep >= 1 chunk byte, drop >= 1
    FrameDecoder decoder;
    test::Collector got;
    decoder.feed(std::span<const uint8_t>(full).first(cut), got);
    decoder.feed(full, got);
    ASSERT_EQ(got.frames.size(), 1U) << cut;
    EXPECT_EQ(got.frames[0], Frame(some_sensor()));
    EXPECT_EQ(decoder.stats().errors(), 1U) << cut;
  }
}

TEST(FrameDecoder, ByteAtATimeEqualsWholeBuffer) {
  Bytes stream;
  for (int i = 0; i < 50; ++i) {
    SensorFrame s = some_sensor();
    s.seq = static_cast<uint32_t>(i);
    const Bytes w = test::encode(s);
    stream.insert(stream.end(), w.begin(), w.end());
    if (i % 7 == 0) stream.insert(stream.end(), {0x13, 0x37, 0x00, 0x05});
  }
  FrameDecoder whole;
  const auto a = test::decode_all(stream, whole);
  FrameDecoder bytewise;
  test::Collector b;
  for (const uint8_t byte : stream) bytewise.feed(std::span<const uint8_t>(&byte, 1), b);
  EXPECT_EQ(a.size(), 50U);
  EXPECT_EQ(a, b.frames);
  EXPECT_EQ(whole.stats().errors(), bytewise.stats().errors());
  // Each insertion holds two chunks ({13 37} and {05}); the very last {05} is never terminated.
  EXPECT_EQ(whole.stats().errors(), 15U);
}

TEST(FrameDecoder, ResetDropsPartialFrameWithoutCountingIt) {
  const Bytes full = test::encode(some_sensor());
  FrameDecoder decoder;
  test::Collector got;
  decoder.feed(std::span<const uint8_t>(full).first(10), got);
  decoder.reset();
  // Without the leading delimiter the rest would be garbage; after reset() the tail is a chunk of
  // its own (one error), and the next whole frame decodes.
  decoder.feed(std::span<const uint8_t>(full).subspan(10), got);
  EXPECT_EQ(decoder.stats().errors(), 1U);
  decoder.feed(full, got);
  EXPECT_EQ(got.frames.size(), 1U);
  EXPECT_EQ(decoder.stats().errors(), 1U);

  FrameDecoder clean;
  clean.feed(std::span<const uint8_t>(full).first(10), got);
  clean.reset();
  clean.feed(full, got);
  EXPECT_EQ(clean.stats().errors(), 0U);
  EXPECT_EQ(clean.stats().frames_ok, 1U);
}

}  // namespace
}  // namespace hil::link
