// CAN codec (classic and FD): a stream of messages decoded by CanDecoder. The input is cut into
// messages: [id lo][id hi / flags][len] then len data bytes. Properties: never crashes; a frame
// the decoder delivers re-encodes (same format) to messages that a fresh decoder turns back into
// the same frame, within what the format carries (classic: 16-bit counters, no rig time).
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <variant>

#include "fuzz_support.hpp"
#include "hil/link/can_codec.hpp"

namespace {

using hil::link::CanDecoder;
using hil::link::CanFormat;
using hil::link::CanMessage;
using hil::link::Frame;

// What a format carries of a frame (classic drops rig time and the high bits of counters).
Frame carried(Frame f, CanFormat format) {
  if (format == CanFormat::kFd) return f;
  if (auto* s = std::get_if<hil::link::SensorFrame>(&f)) s->rig_time_ns = 0;
  if (auto* a = std::get_if<hil::link::ActuatorFrame>(&f)) a->dut_seq &= 0xFFFF;
  if (auto* h = std::get_if<hil::link::Heartbeat>(&f)) h->seq &= 0xFFFF;
  return f;
}

void check_round_trip(const Frame& f, const CanMessage& last, uint32_t base) {
  const CanFormat format =
      last.len > hil::link::kCanClassicMaxLen ? CanFormat::kFd : CanFormat::kClassic;
  std::array<CanMessage, hil::link::kMaxCanMessagesPerFrame> out{};
  const std::size_t n = hil::link::encode_can(f, {base, format}, out);
  if (n == 0) hil::fuzz::finding("a delivered CAN frame does not encode");
  CanDecoder again(base);
  Frame g;
  int delivered = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (again.feed(out[i], g)) {
      ++delivered;
      if (!(carried(g, format) == carried(f, format))) {
        hil::fuzz::finding("re-encoded CAN frame decodes differently");
      }
    }
  }
  if (delivered != 1) hil::fuzz::finding("re-encoded CAN frame not delivered exactly once");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // First byte: the ID base (a valid one: a multiple of 32 below 0x7E0).
  const uint32_t base = (data[0] % 63u) * hil::link::kCanIdBlockSize;
  CanDecoder decoder(base);
  std::size_t at = 1;
  uint64_t fed = 0, frames = 0;
  while (at + 3 <= size) {
    CanMessage m;
    m.id = static_cast<uint32_t>(data[at] | ((data[at + 1] & 0x07) << 8));
    m.fd = (data[at + 1] & 0x80) != 0;
    m.len = static_cast<uint8_t>(data[at + 2] % (hil::link::kCanFdMaxLen + 1));
    at += 3;
    const std::size_t n = std::min<std::size_t>(m.len, size - at);
    std::copy_n(data + at, n, m.data.begin());
    at += n;
    Frame f;
    ++fed;
    if (decoder.feed(m, f)) {
      ++frames;
      check_round_trip(f, m, base);
    }
  }
  const auto& st = decoder.stats();
  if (st.messages_in != fed || st.frames_ok != frames) hil::fuzz::finding("CAN counters wrong");
  return 0;
}
