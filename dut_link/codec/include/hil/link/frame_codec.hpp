#pragma once
// Frame <-> bytes on the wire (protocol v2, docs/protocol.md).
// Wire: 0x00, COBS(type byte + little-endian payload + CRC-16/CCITT-FALSE over type+payload,
// little-endian), 0x00. The leading 0x00 makes the receiver resynchronise after a truncated frame
// or garbage; two 0x00 in a row are an empty chunk and ignored.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hil/link/cobs.hpp"
#include "hil/link/frames.hpp"

namespace hil::link {

// Payload sizes (after the type byte, before the CRC).
inline constexpr std::size_t kSensorPayloadFixedSize = 13;   // seq, rig_time_ns, channel_count
inline constexpr std::size_t kActuatorPayloadFixedSize = 9;  // dut_seq, sensor_seq, channel_count
// version, role, seq, uptime_ms, plant_id, port_table_hash
inline constexpr std::size_t kHeartbeatPayloadSize = 15;
inline constexpr std::size_t kCrcSize = 2;
// Largest unstuffed frame: type + sensor payload with kMaxChannels counts + CRC.
inline constexpr std::size_t kMaxRawFrameSize =
    1 + kSensorPayloadFixedSize + 4 * kMaxChannels + kCrcSize;
// Largest COBS chunk between two delimiters.
inline constexpr std::size_t kMaxEncodedChunkSize = cobs_max_encoded_size(kMaxRawFrameSize);
// Worst case on the wire, including the leading and trailing 0x00.
inline constexpr std::size_t kMaxEncodedFrameSize = kMaxEncodedChunkSize + 2;
// Smallest frame on the wire, including both delimiters: since v2 a one-channel actuator frame
// (14 raw bytes; a heartbeat has 18). COBS adds exactly one byte to a chunk this short.
inline constexpr std::size_t kMinRawFrameSize =
    std::min({1 + kSensorPayloadFixedSize + 4 + kCrcSize,
              1 + kActuatorPayloadFixedSize + 2 + kCrcSize, 1 + kHeartbeatPayloadSize + kCrcSize});
inline constexpr std::size_t kMinEncodedFrameSize = kMinRawFrameSize + 1 + 2;

// Writes the complete wire form of `f` (both delimiters) into `out`. Returns the bytes written, or
// 0 if `out` is too small, channel_count is outside 1..kMaxChannels or a heartbeat's role is not
// kRig/kDut. Channels beyond channel_count are not sent. A duty of -32768 is sent as -32767.
// protocol_version is sent as given (so tests can send other versions). RT-safe.
std::size_t encode_frame(const Frame& f, std::span<uint8_t> out) noexcept;

// Decoder counters. Every rejected non-empty chunk between delimiters counts exactly one error, in
// the first matching field in this order (docs/protocol.md, "Decoder rules").
struct DecodeStats {
  uint64_t frames_ok = 0;       // frames delivered
  uint64_t crc_errors = 0;      // CRC mismatch
  uint64_t cobs_errors = 0;     // malformed COBS (a code byte points past the chunk end)
  uint64_t length_errors = 0;   // decoded size does not fit the frame type / channel_count
  uint64_t unknown_type = 0;    // valid CRC, type byte not 0x01..0x03
  uint64_t version_errors = 0;  // heartbeat with protocol_version != kProtocolVersion
  uint64_t value_errors = 0;    // field outside its range (heartbeat role not 0/1)
  uint64_t oversize = 0;  // chunk longer than kMaxEncodedChunkSize (counted when it overflows)
  uint64_t bytes_in = 0;  // every byte fed, delimiters included

  uint64_t errors() const noexcept {
    return crc_errors + cobs_errors + length_errors + unknown_type + version_errors + value_errors +
           oversize;
  }
};

// Stream decoder: feed it bytes as they arrive, in any split; it calls on_frame(const Frame&) for
// every valid frame, in order. Fixed internal buffer, no allocation. RT-safe.
class FrameDecoder {
 public:
  template <class OnFrame>
  void feed(std::span<const uint8_t> bytes, OnFrame&& on_frame) noexcept {
    stats_.bytes_in += bytes.size();
    for (const uint8_t byte : bytes) {
      if (byte == 0) {
        if (!discarding_ && size_ > 0) {
          Frame frame;
          if (finish_chunk(frame)) on_frame(static_cast<const Frame&>(frame));
        }
        size_ = 0;
        discarding_ = false;
      } else if (!discarding_) {
        if (size_ == chunk_.size()) {
          ++stats_.oversize;  // counted once; the rest up to the next delimiter is skipped
          discarding_ = true;
          size_ = 0;
        } else {
          chunk_[size_++] = byte;
        }
      }
    }
  }

  const DecodeStats& stats() const noexcept { return stats_; }

  // Drops a partially received chunk (e.g. after a hang-up) without counting it. Keeps stats.
  void reset() noexcept {
    size_ = 0;
    discarding_ = false;
  }

 private:
  // Decodes the buffered chunk; true and `out` set if it is a valid frame, else counts the error.
  bool finish_chunk(Frame& out) noexcept;

  std::array<uint8_t, kMaxEncodedChunkSize> chunk_{};
  std::size_t size_ = 0;
  bool discarding_ = false;
  DecodeStats stats_{};
};

}  // namespace hil::link
