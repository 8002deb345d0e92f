#pragma once
// Consistent Overhead Byte Stuffing (Cheshire & Baker): removes every 0x00 from a buffer so that
// 0x00 can delimit frames. Encode/decode into caller buffers; no allocation. RT-safe.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace hil::link {

// Worst-case encoded size of `raw_size` input bytes (one code byte per started 254-byte block,
// plus the final code byte).
constexpr std::size_t cobs_max_encoded_size(std::size_t raw_size) noexcept {
  return raw_size + raw_size / 254 + 1;
}

// Encodes `in` into `out` (no delimiters). Returns the number of bytes written (always >= 1), or 0
// if `out` is too small; out.size() >= cobs_max_encoded_size(in.size()) always suffices.
// A block of 254 non-zero bytes is closed with code 0xFF and followed by a new block, so an input
// ending exactly at a block boundary ends with the code byte 0x01.
std::size_t cobs_encode(std::span<const uint8_t> in, std::span<uint8_t> out) noexcept;

// Decodes one COBS chunk (no delimiters). Returns the decoded size, or nullopt if the chunk is
// malformed (contains 0x00, a code byte points past its end, or it is empty) or `out` is too small;
// out.size() >= in.size() always suffices. Accepts both forms of a block-boundary ending (with or
// without the trailing 0x01).
std::optional<std::size_t> cobs_decode(std::span<const uint8_t> in,
                                       std::span<uint8_t> out) noexcept;

}  // namespace hil::link
