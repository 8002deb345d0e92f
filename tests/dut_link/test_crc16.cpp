#include "hil/link/crc16.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string_view>
#include <vector>

namespace hil::link {
namespace {

std::span<const uint8_t> bytes_of(std::string_view s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

// Bit-by-bit definition, independent of the table.
uint16_t crc_bitwise(std::span<const uint8_t> data) {
  unsigned crc = 0xFFFF;
  for (const uint8_t byte : data) {
    crc ^= static_cast<unsigned>(byte) << 8;
    for (int i = 0; i < 8; ++i)
      crc = (crc & 0x8000U) ? ((crc << 1) ^ 0x1021U) & 0xFFFFU : (crc << 1) & 0xFFFFU;
  }
  return static_cast<uint16_t>(crc);
}

TEST(Crc16, CheckValue) {
  EXPECT_EQ(crc16_ccitt_false(bytes_of("123456789")), 0x29B1);
}

TEST(Crc16, KnownAnswers) {
  EXPECT_EQ(crc16_ccitt_false({}), 0xFFFF);
  EXPECT_EQ(crc16_ccitt_false(bytes_of("A")), 0xB915);
  const uint8_t zero[] = {0x00};
  EXPECT_EQ(crc16_ccitt_false(zero), 0xE1F0);
  const uint8_t ones[] = {0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(crc16_ccitt_false(ones), 0x1D0F);
}

TEST(Crc16, UsableAtCompileTime) {
  constexpr uint8_t data[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  static_assert(crc16_ccitt_false(data) == 0x29B1);
  SUCCEED();
}

TEST(Crc16, IncrementalEqualsOneShot) {
  const auto all = bytes_of("123456789");
  for (std::size_t split = 0; split <= all.size(); ++split) {
    const uint16_t first = crc16_ccitt_false(all.first(split));
    EXPECT_EQ(crc16_ccitt_false(all.subspan(split), first), 0x29B1) << split;
  }
}

TEST(Crc16, TableMatchesBitwiseDefinition) {
  std::mt19937 rng(1234);
  for (int n = 0; n < 300; ++n) {
    std::vector<uint8_t> data(static_cast<std::size_t>(n));
    for (auto& b : data) b = static_cast<uint8_t>(rng());
    EXPECT_EQ(crc16_ccitt_false(data), crc_bitwise(data)) << n;
  }
}

TEST(Crc16, DetectsEverySingleBitFlip) {
  std::vector<uint8_t> data(30);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i * 37 + 5);
  const uint16_t good = crc16_ccitt_false(data);
  for (std::size_t bit = 0; bit < data.size() * 8; ++bit) {
    auto flipped = data;
    flipped[bit / 8] ^= static_cast<uint8_t>(1U << (bit % 8));
    EXPECT_NE(crc16_ccitt_false(flipped), good) << bit;
  }
}

}  // namespace
}  // namespace hil::link
