// Serial stream decoder (FrameDecoder): arbitrary bytes in arbitrary chunks. Properties: never
// crashes; every accepted frame re-encodes to bytes that decode to the same frame; the counters
// add up (every byte counted, at most one verdict per chunk).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzz_support.hpp"
#include "hil/link/frame_codec.hpp"

namespace {

using hil::link::Frame;
using hil::link::FrameDecoder;

void check_round_trip(const Frame& f) {
  std::array<uint8_t, hil::link::kMaxEncodedFrameSize> wire{};
  const std::size_t n = hil::link::encode_frame(f, wire);
  if (n == 0) hil::fuzz::finding("an accepted frame does not encode");
  FrameDecoder again;
  int delivered = 0;
  again.feed(std::span<const uint8_t>(wire.data(), n), [&](const Frame& g) {
    ++delivered;
    if (!(g == f)) hil::fuzz::finding("re-encoded frame decodes differently");
  });
  if (delivered != 1) hil::fuzz::finding("re-encoded frame not delivered exactly once");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  // The first byte seeds the chunking: chunk lengths come from a tiny LCG over it, so the same
  // stream is cut differently by different inputs.
  if (size == 0) return 0;
  uint32_t state = data[0] | 1u;
  const std::span<const uint8_t> stream(data + 1, size - 1);
  FrameDecoder decoder;
  uint64_t frames = 0;
  std::size_t at = 0;
  while (at < stream.size()) {
    state = state * 1103515245u + 12345u;
    const std::size_t chunk = std::min<std::size_t>(1 + (state >> 16) % 64, stream.size() - at);
    decoder.feed(stream.subspan(at, chunk), [&](const Frame& f) {
      ++frames;
      check_round_trip(f);
    });
    at += chunk;
  }
  const auto& st = decoder.stats();
  if (st.bytes_in != stream.size()) hil::fuzz::finding("bytes_in does not count every byte");
  if (st.frames_ok != frames) hil::fuzz::finding("frames_ok differs from frames delivered");
  // Every delivered frame or error is one chunk, and a chunk takes at least one byte + delimiter.
  if (st.frames_ok + st.errors() > stream.size()) hil::fuzz::finding("more verdicts than chunks");
  return 0;
}
