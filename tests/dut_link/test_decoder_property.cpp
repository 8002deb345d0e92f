// Property test: a long stream of valid frames interleaved with garbage, truncated frames and
// single-bit flips. Fixed seed, so a failure is reproducible.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "hil/link/frame_codec.hpp"
#include "link_test_util.hpp"

namespace hil::link {
namespace {

using test::Bytes;
using Rng = std::mt19937_64;

constexpr uint64_t kSeed = 0x5EED'2024'0001ULL;
constexpr std::size_t kSegments = 220'000;  // about 60 % valid: > 130k valid frames

enum class Kind { kValid, kTruncated, kBitFlip, kGarbage };

struct Segment {
  Kind kind = Kind::kValid;
  Bytes bytes;
  Frame frame;  // what was sent (kValid only)
  uint64_t expected_errors = 0;
};

int32_t random_i32(Rng& rng) {
  constexpr int32_t kEdges[] = {std::numeric_limits<int32_t>::min(),
                                std::numeric_limits<int32_t>::max(), 0, -1, 1};
  if (rng() % 8 == 0) return kEdges[rng() % 5];
  return static_cast<int32_t>(static_cast<uint32_t>(rng()));
}

int16_t random_duty(Rng& rng) {
  constexpr int16_t kEdges[] = {-32767, 32767, 0, -1, 1};
  if (rng() % 8 == 0) return kEdges[rng() % 5];
  return static_cast<int16_t>(static_cast<int>(rng() % 65535) - 32767);
}

struct FrameSource {
  uint32_t sensor_seq = std::numeric_limits<uint32_t>::max() - 40'000;  // wraps during the test
  uint32_t dut_seq = 0;
  uint32_t heartbeat_seq = 0;

  Frame next(Rng& rng) {
    const auto kind = rng() % 10;
    if (kind < 5) {
      SensorFrame s;
      s.seq = sensor_seq++;
      s.rig_time_ns = static_cast<int64_t>(rng());
      s.channel_count = static_cast<uint8_t>(1 + rng() % kMaxChannels);
      for (std::size_t i = 0; i < s.channel_count; ++i) s.counts[i] = random_i32(rng);
      return s;
    }
    if (kind < 9) {
      ActuatorFrame a;
      a.dut_seq = dut_seq++;
      a.sensor_seq = sensor_seq - 1;
      a.channel_count = static_cast<uint8_t>(1 + rng() % kMaxChannels);
      for (std::size_t i = 0; i < a.channel_count; ++i) a.duty_q15[i] = random_duty(rng);
      return a;
    }
    Heartbeat h;
    h.role = rng() % 2 ? Role::kDut : Role::kRig;
    h.seq = heartbeat_seq++;
    h.uptime_ms = static_cast<uint32_t>(rng());
    return h;
  }
};

// Non-empty runs of non-zero bytes in `bytes`, each assumed terminated (by a 0x00 inside or the
// next segment's leading 0x00): the number of chunks the decoder must reject.
uint64_t count_chunks(const Bytes& bytes) {
  uint64_t chunks = 0;
  bool in_chunk = false;
  for (const uint8_t b : bytes) {
    if (b != 0 && !in_chunk) ++chunks;
    in_chunk = b != 0;
  }
  return chunks;
}

// True if a fresh decoder accepts any frame from `bytes` framed by delimiters. Damage that
// happens to yield a valid frame (CRC-16 misses about 1 in 65536 multi-bit errors, and garbage can
// be a valid frame by chance) is undetectable by any decoder; the generator avoids it.
bool decodes_anything(const Bytes& bytes) {
  Bytes framed{0};
  framed.insert(framed.end(), bytes.begin(), bytes.end());
  framed.push_back(0);
  FrameDecoder fresh;
  bool any = false;
  fresh.feed(framed, [&](const Frame&) { any = true; });
  return any;
}

Bytes make_garbage(Rng& rng) {
  Bytes g;
  if (rng() % 10 == 0) {  // long run without a delimiter: oversize
    g.resize(kMaxEncodedChunkSize + 1 + rng() % 300);
    for (auto& b : g) b = static_cast<uint8_t>(1 + rng() % 255);
    return g;
  }
  g.resize(1 + rng() % 80);
  for (auto& b : g) b = rng() % 8 == 0 ? 0 : static_cast<uint8_t>(1 + rng() % 255);
  return g;
}

std::vector<Segment> make_stream(Rng& rng, std::size_t count, uint64_t& regenerated) {
  FrameSource source;
  std::vector<Segment> segments;
  segments.reserve(count);
  bool prev_ends_with_zero = true;
  for (std::size_t i = 0; i < count; ++i) {
    Segment seg;
    const auto roll = rng() % 100;
    const bool last = i + 1 == count;
    if (last || roll < 60) {
      seg.kind = Kind::kValid;
    } else if (roll < 72) {
      seg.kind = Kind::kTruncated;
    } else if (roll < 87) {
      seg.kind = Kind::kBitFlip;
    } else {
      // Garbage may start with a non-zero byte, so it must follow a terminated chunk.
      seg.kind = prev_ends_with_zero ? Kind::kGarbage : Kind::kBitFlip;
    }
    for (;;) {
      if (seg.kind == Kind::kGarbage) {
        seg.bytes = make_garbage(rng);
      } else {
        seg.frame = source.next(rng);
        seg.bytes = test::encode(seg.frame);
        if (seg.kind == Kind::kTruncated) {
          // Keep the leading 0x00 and 1 .. (chunk - 1) chunk bytes; no trailing delimiter.
          const std::size_t chunk = seg.bytes.size() - 2;
          seg.bytes.resize(1 + 1 + rng() % (chunk - 1));
        } else if (seg.kind == Kind::kBitFlip) {
          // One bit inside the COBS chunk (not a delimiter: a lost delimiter merges two chunks).
          const std::size_t chunk = seg.bytes.size() - 2;
          const std::size_t bit = rng() % (chunk * 8);
          seg.bytes[1 + bit / 8] ^= static_cast<uint8_t>(1U << (bit % 8));
        }
      }
      if (seg.kind == Kind::kValid || !decodes_anything(seg.bytes)) break;
      ++regenerated;
    }
    seg.expected_errors = seg.kind == Kind::kValid ? 0 : count_chunks(seg.bytes);
    prev_ends_with_zero = seg.bytes.back() == 0;
    segments.push_back(std::move(seg));
  }
  return segments;
}

TEST(FrameDecoderProperty, ValidFramesSurviveGarbageTruncationAndBitFlips) {
  Rng rng(kSeed);
  uint64_t regenerated = 0;
  const std::vector<Segment> segments = make_stream(rng, kSegments, regenerated);

  FrameDecoder decoder;
  std::vector<Frame> delivered;
  auto sink = [&](const Frame& f) { delivered.push_back(f); };

  uint64_t valid_sent = 0;
  uint64_t damaged_sent = 0;
  uint64_t expected_total_errors = 0;
  uint64_t mis_decodes = 0;         // delivered frame != the frame sent in that segment
  uint64_t damaged_delivered = 0;   // a frame came out of a damaged or garbage segment
  uint64_t wrong_error_counts = 0;  // error counter did not rise by the expected amount
  uint64_t undetected_damage = 0;   // damaged frame segment with no error counted
  std::size_t first_failure = segments.size();
  bool consumed_first_byte = false;

  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& seg = segments[i];
    const uint64_t errors_before = decoder.stats().errors();
    const std::size_t delivered_before = delivered.size();
    std::span<const uint8_t> bytes(seg.bytes);
    if (consumed_first_byte) bytes = bytes.subspan(1);
    decoder.feed(bytes, sink);
    consumed_first_byte = false;
    if (seg.bytes.back() != 0) {
      // The chunk ends with the next segment's leading delimiter; feed it now.
      const Bytes& next = segments.at(i + 1).bytes;
      ASSERT_EQ(next.front(), 0) << "generator bug at " << i;
      decoder.feed(std::span<const uint8_t>(next).first(1), sink);
      consumed_first_byte = true;
    }
    const uint64_t new_errors = decoder.stats().errors() - errors_before;
    const std::size_t new_frames = delivered.size() - delivered_before;
    bool ok = true;
    if (seg.kind == Kind::kValid) {
      ++valid_sent;
      if (new_frames != 1 || !(delivered.back() == seg.frame)) {
        ++mis_decodes;
        ok = false;
      }
    } else {
      if (seg.kind != Kind::kGarbage) ++damaged_sent;
      if (new_frames != 0) {
        ++damaged_delivered;
        ok = false;
      }
      if (seg.kind != Kind::kGarbage && new_errors == 0) {
        ++undetected_damage;
        ok = false;
      }
    }
    if (new_errors != seg.expected_errors) {
      ++wrong_error_counts;
      ok = false;
    }
    expected_total_errors += seg.expected_errors;
    if (!ok && first_failure == segments.size()) first_failure = i;
  }

  const DecodeStats& st = decoder.stats();
  RecordProperty("valid_frames", std::to_string(valid_sent));
  RecordProperty("damaged_frames", std::to_string(damaged_sent));
  RecordProperty("regenerated_undetectable", std::to_string(regenerated));
  std::cout << "valid " << valid_sent << ", damaged " << damaged_sent << ", errors " << st.errors()
            << " (crc " << st.crc_errors << ", cobs " << st.cobs_errors << ", length "
            << st.length_errors << ", unknown_type " << st.unknown_type << ", version "
            << st.version_errors << ", value " << st.value_errors << ", oversize " << st.oversize
            << "), regenerated " << regenerated << "\n";

  EXPECT_GE(valid_sent, 100'000U);
  EXPECT_EQ(mis_decodes, 0U) << "first failing segment " << first_failure;
  EXPECT_EQ(damaged_delivered, 0U) << "first failing segment " << first_failure;
  EXPECT_EQ(undetected_damage, 0U) << "first failing segment " << first_failure;
  EXPECT_EQ(wrong_error_counts, 0U) << "first failing segment " << first_failure;
  EXPECT_EQ(delivered.size(), valid_sent);
  EXPECT_EQ(st.frames_ok, valid_sent);
  EXPECT_EQ(st.errors(), expected_total_errors);
  uint64_t bytes_total = 0;
  for (const auto& seg : segments) bytes_total += seg.bytes.size();
  EXPECT_EQ(st.bytes_in, bytes_total);
  // The stream exercises every structural error path.
  EXPECT_GT(st.crc_errors, 0U);
  EXPECT_GT(st.cobs_errors, 0U);
  EXPECT_GT(st.length_errors, 0U);
  EXPECT_GT(st.oversize, 0U);
  // Undetectable damage is rare (~1e-5 per damaged segment); many regenerations mean a weak check.
  EXPECT_LT(regenerated, 20U);
}

}  // namespace
}  // namespace hil::link
