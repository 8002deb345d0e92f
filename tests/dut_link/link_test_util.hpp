#pragma once
// Helpers shared by the dut_link tests: hand-built wire chunks and a collecting frame sink.

#include <cstdint>
#include <span>
#include <vector>

#include "hil/link/cobs.hpp"
#include "hil/link/crc16.hpp"
#include "hil/link/frame_codec.hpp"
#include "hil/link/frames.hpp"

namespace hil::link::test {

using Bytes = std::vector<uint8_t>;

// body (type byte + payload) -> body + CRC (little-endian).
inline Bytes with_crc(Bytes body) {
  const uint16_t crc = crc16_ccitt_false(body);
  body.push_back(static_cast<uint8_t>(crc & 0xFF));
  body.push_back(static_cast<uint8_t>(crc >> 8));
  return body;
}

inline Bytes cobs(const Bytes& raw) {
  Bytes out(cobs_max_encoded_size(raw.size()));
  out.resize(cobs_encode(raw, out));
  return out;
}

// 0x00 + COBS(raw) + 0x00.
inline Bytes wire(const Bytes& raw) {
  Bytes out{0};
  const Bytes chunk = cobs(raw);
  out.insert(out.end(), chunk.begin(), chunk.end());
  out.push_back(0);
  return out;
}

inline Bytes encode(const Frame& f) {
  Bytes out(kMaxEncodedFrameSize);
  out.resize(encode_frame(f, out));
  return out;
}

inline void put_le(Bytes& b, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

struct Collector {
  std::vector<Frame> frames;
  void operator()(const Frame& f) { frames.push_back(f); }
};

inline std::vector<Frame> decode_all(const Bytes& bytes, FrameDecoder& decoder) {
  Collector c;
  decoder.feed(bytes, c);
  return c.frames;
}

}  // namespace hil::link::test
