#include "hil/link/cobs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace hil::link {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes encode(const Bytes& in) {
  Bytes out(cobs_max_encoded_size(in.size()));
  const std::size_t n = cobs_encode(in, out);
  EXPECT_GT(n, 0U);
  out.resize(n);
  return out;
}

std::optional<Bytes> decode(const Bytes& in) {
  Bytes out(in.size());
  const auto n = cobs_decode(in, out);
  if (!n) return std::nullopt;
  out.resize(*n);
  return out;
}

Bytes iota_bytes(uint8_t first, std::size_t count) {
  Bytes b(count);
  for (std::size_t i = 0; i < count; ++i) b[i] = static_cast<uint8_t>(first + i);
  return b;
}

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

void expect_round_trip(const Bytes& raw) {
  const Bytes enc = encode(raw);
  EXPECT_EQ(std::count(enc.begin(), enc.end(), 0), 0) << "encoded data must contain no zero";
  EXPECT_LE(enc.size(), cobs_max_encoded_size(raw.size()));
  const auto dec = decode(enc);
  ASSERT_TRUE(dec.has_value()) << raw.size();
  EXPECT_EQ(*dec, raw);
}

TEST(Cobs, KnownVectors) {
  EXPECT_EQ(encode({}), (Bytes{0x01}));
  EXPECT_EQ(encode({0x00}), (Bytes{0x01, 0x01}));
  EXPECT_EQ(encode({0x00, 0x00}), (Bytes{0x01, 0x01, 0x01}));
  EXPECT_EQ(encode({0x00, 0x11, 0x00}), (Bytes{0x01, 0x02, 0x11, 0x01}));
  EXPECT_EQ(encode({0x11, 0x22, 0x00, 0x33}), (Bytes{0x03, 0x11, 0x22, 0x02, 0x33}));
  EXPECT_EQ(encode({0x11, 0x22, 0x33, 0x44}), (Bytes{0x05, 0x11, 0x22, 0x33, 0x44}));
  EXPECT_EQ(encode({0x11, 0x00, 0x00, 0x00}), (Bytes{0x02, 0x11, 0x01, 0x01, 0x01}));
}

TEST(Cobs, Run254NonZeroBytes) {
  const Bytes raw = iota_bytes(0x01, 254);  // 01..FE
  // A full block (code 0xFF) carries no implied zero; the encoder then opens an empty block.
  EXPECT_EQ(encode(raw), concat({{0xFF}, raw, {0x01}}));
  expect_round_trip(raw);
  // The shorter form without the trailing empty block decodes to the same bytes.
  EXPECT_EQ(decode(concat({{0xFF}, raw})), raw);
}

TEST(Cobs, Run255NonZeroBytes) {
  const Bytes raw = iota_bytes(0x01, 255);  // 01..FF
  EXPECT_EQ(encode(raw), concat({{0xFF}, iota_bytes(0x01, 254), {0x02, 0xFF}}));
  expect_round_trip(raw);
}

TEST(Cobs, ZeroThen254NonZero) {
  const Bytes raw = concat({{0x00}, iota_bytes(0x01, 254)});
  EXPECT_EQ(encode(raw), concat({{0x01, 0xFF}, iota_bytes(0x01, 254), {0x01}}));
  expect_round_trip(raw);
}

TEST(Cobs, Run254ThenZero) {
  const Bytes raw = concat({iota_bytes(0x02, 254), {0x00}});  // 02..FF 00
  EXPECT_EQ(encode(raw), concat({{0xFF}, iota_bytes(0x02, 254), {0x01, 0x01}}));
  expect_round_trip(raw);
}

TEST(Cobs, AllZeroPayloads) {
  for (std::size_t n = 0; n <= 600; ++n) {
    const Bytes raw(n, 0x00);
    const Bytes enc = encode(raw);
    EXPECT_EQ(enc, Bytes(n + 1, 0x01)) << n;
    expect_round_trip(raw);
  }
}

TEST(Cobs, RandomRoundTrips) {
  std::mt19937 rng(42);
  for (int iter = 0; iter < 3000; ++iter) {
    const std::size_t n = rng() % 1100;
    const unsigned zero_percent = rng() % 101;
    Bytes raw(n);
    for (auto& b : raw)
      b = (rng() % 100 < zero_percent) ? 0 : static_cast<uint8_t>(1 + rng() % 255);
    expect_round_trip(raw);
  }
}

TEST(Cobs, EncodeIntoTooSmallBufferReturnsZero) {
  const std::vector<Bytes> inputs = {{},
                                     {0x00},
                                     {0x11, 0x22, 0x00, 0x33},
                                     iota_bytes(0x01, 254),
                                     iota_bytes(0x01, 255),
                                     Bytes(40, 0x00)};
  for (const auto& raw : inputs) {
    const std::size_t needed = encode(raw).size();
    for (std::size_t size = 0; size < needed; ++size) {
      Bytes out(size + 8, 0xAA);
      EXPECT_EQ(cobs_encode(raw, std::span<uint8_t>(out.data(), size)), 0U)
          << raw.size() << " into " << size;
      EXPECT_TRUE(std::all_of(out.begin() + static_cast<long>(size), out.end(), [](uint8_t b) {
        return b == 0xAA;
      })) << "wrote past the buffer";
    }
    Bytes exact(needed);
    EXPECT_EQ(cobs_encode(raw, exact), needed);
  }
}

TEST(Cobs, DecodeRejectsMalformedChunks) {
  EXPECT_FALSE(decode({}).has_value());                  // empty
  EXPECT_FALSE(decode({0x05, 0x11, 0x22}).has_value());  // block runs past the end
  EXPECT_FALSE(decode({0x02}).has_value());              // one data byte missing
  EXPECT_FALSE(decode({0x03, 0x11, 0x00}).has_value());  // zero inside
  EXPECT_FALSE(decode({0x00}).has_value());              // zero code byte
  EXPECT_FALSE(decode({0x02, 0x11, 0x03, 0x22}).has_value());
}

TEST(Cobs, DecodeIntoTooSmallBufferFails) {
  const Bytes enc = encode({0x11, 0x22, 0x00, 0x33});
  Bytes out(3);
  EXPECT_FALSE(cobs_decode(enc, out).has_value());
  Bytes enough(4);
  EXPECT_EQ(cobs_decode(enc, enough), std::optional<std::size_t>(4));
}

}  // namespace
}  // namespace hil::link
