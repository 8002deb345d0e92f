#include "hil/link/cobs.hpp"

namespace hil::link {

std::size_t cobs_encode(std::span<const uint8_t> in, std::span<uint8_t> out) noexcept {
  if (out.empty()) return 0;
  std::size_t code_pos = 0;  // where the current block's code byte goes
  std::size_t write = 1;
  uint8_t code = 1;  // 1 + number of data bytes in the current block
  for (const uint8_t byte : in) {
    if (byte == 0) {
      out[code_pos] = code;
      code_pos = write++;
      code = 1;
      if (code_pos >= out.size()) return 0;
      continue;
    }
    if (write >= out.size()) return 0;
    out[write++] = byte;
    if (++code == 0xFF) {  // 254 data bytes: close the block without an implied zero
      out[code_pos] = code;
      code_pos = write++;
      code = 1;
      if (code_pos >= out.size()) return 0;
    }
  }
  out[code_pos] = code;
  return write;
}

std::optional<std::size_t> cobs_decode(std::span<const uint8_t> in,
                                       std::span<uint8_t> out) noexcept {
  if (in.empty()) return std::nullopt;
  std::size_t read = 0;
  std::size_t write = 0;
  while (read < in.size()) {
    const uint8_t code = in[read++];
    if (code == 0) return std::nullopt;
    const std::size_t data_bytes = static_cast<std::size_t>(code) - 1;
    if (data_bytes > in.size() - read) return std::nullopt;  // block runs past the chunk
    if (data_bytes > out.size() - write) return std::nullopt;
    for (std::size_t i = 0; i < data_bytes; ++i) {
      const uint8_t byte = in[read++];
      if (byte == 0) return std::nullopt;
      out[write++] = byte;
    }
    // Every block but the last and but a full (0xFF) one stands for a following zero.
    if (code != 0xFF && read < in.size()) {
      if (write >= out.size()) return std::nullopt;
      out[write++] = 0;
    }
  }
  return write;
}

}  // namespace hil::link
