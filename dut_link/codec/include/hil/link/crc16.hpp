#pragma once
// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no input/output reflection, xorout 0.
// Check value: crc16_ccitt_false("123456789") == 0x29B1.

#include <array>
#include <cstdint>
#include <span>

namespace hil::link {

inline constexpr uint16_t kCrc16Init = 0xFFFF;

namespace detail {
constexpr std::array<uint16_t, 256> make_crc16_table() noexcept {
  std::array<uint16_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned crc = i << 8;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000U) != 0 ? (crc << 1) ^ 0x1021U : crc << 1;
    }
    table[i] = static_cast<uint16_t>(crc & 0xFFFFU);
  }
  return table;
}
inline constexpr std::array<uint16_t, 256> kCrc16Table = make_crc16_table();
}  // namespace detail

// Table driven; pass the previous result as `crc` to continue over several buffers. RT-safe.
constexpr uint16_t crc16_ccitt_false(std::span<const uint8_t> data,
                                     uint16_t crc = kCrc16Init) noexcept {
  for (const uint8_t byte : data) {
    const unsigned index = ((static_cast<unsigned>(crc) >> 8) ^ byte) & 0xFFU;
    crc = static_cast<uint16_t>((static_cast<unsigned>(crc) << 8) ^ detail::kCrc16Table[index]);
  }
  return crc;
}

}  // namespace hil::link
