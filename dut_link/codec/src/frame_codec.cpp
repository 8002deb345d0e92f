#include "hil/link/frame_codec.hpp"

#include "hil/link/crc16.hpp"
#include "hil/link/frame_visit.hpp"

namespace hil::link {
namespace {

// Little-endian field writer over a fixed raw-frame buffer (sizes are checked by the caller).
class Writer {
 public:
  explicit Writer(std::span<uint8_t> buf) noexcept : buf_(buf) {}
  void u8(uint8_t v) noexcept { buf_[pos_++] = v; }
  void u16(uint16_t v) noexcept { put(v, 2); }
  void u32(uint32_t v) noexcept { put(v, 4); }
  void u64(uint64_t v) noexcept { put(v, 8); }
  std::size_t size() const noexcept { return pos_; }

 private:
  void put(uint64_t v, int bytes) noexcept {
    for (int i = 0; i < bytes; ++i) buf_[pos_++] = static_cast<uint8_t>(v >> (8 * i));
  }
  std::span<uint8_t> buf_;
  std::size_t pos_ = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const uint8_t> buf) noexcept : buf_(buf) {}
  uint8_t u8() noexcept { return buf_[pos_++]; }
  uint16_t u16() noexcept { return static_cast<uint16_t>(get(2)); }
  uint32_t u32() noexcept { return static_cast<uint32_t>(get(4)); }
  uint64_t u64() noexcept { return get(8); }

 private:
  uint64_t get(int bytes) noexcept {
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(buf_[pos_++]) << (8 * i);
    return v;
  }
  std::span<const uint8_t> buf_;
  std::size_t pos_ = 0;
};

bool valid_channel_count(uint8_t n) noexcept {
  return n >= 1 && n <= kMaxChannels;
}

// Type byte + payload into `w`; false if the frame cannot be encoded.
bool write_body(const Frame& f, Writer& w) noexcept {
  return visit_frame(f, Overloaded{
                            [&](const SensorFrame& s) {
                              if (!valid_channel_count(s.channel_count)) return false;
                              w.u8(static_cast<uint8_t>(FrameType::kSensor));
                              w.u32(s.seq);
                              w.u64(static_cast<uint64_t>(s.rig_time_ns));
                              w.u8(s.channel_count);
                              for (std::size_t i = 0; i < s.channel_count; ++i)
                                w.u32(static_cast<uint32_t>(s.counts[i]));
                              return true;
                            },
                            [&](const ActuatorFrame& a) {
                              if (!valid_channel_count(a.channel_count)) return false;
                              w.u8(static_cast<uint8_t>(FrameType::kActuator));
                              w.u32(a.dut_seq);
                              w.u32(a.sensor_seq);
                              w.u8(a.channel_count);
                              for (std::size_t i = 0; i < a.channel_count; ++i) {
                                const int16_t duty =
                                    a.duty_q15[i] < -kDutyQ15Max ? -kDutyQ15Max : a.duty_q15[i];
                                w.u16(static_cast<uint16_t>(duty));
                              }
                              return true;
                            },
                            [&](const Heartbeat& h) {
                              if (h.role != Role::kRig && h.role != Role::kDut) return false;
                              w.u8(static_cast<uint8_t>(FrameType::kHeartbeat));
                              w.u8(h.protocol_version);
                              w.u8(static_cast<uint8_t>(h.role));
                              w.u32(h.seq);
                              w.u32(h.uptime_ms);
                              w.u8(static_cast<uint8_t>(h.plant_id));
                              w.u32(h.port_table_hash);
                              return true;
                            },
                        });
}

}  // namespace

std::size_t encode_frame(const Frame& f, std::span<uint8_t> out) noexcept {
  std::array<uint8_t, kMaxRawFrameSize> raw;
  Writer w(raw);
  if (!write_body(f, w)) return 0;
  const uint16_t crc = crc16_ccitt_false(std::span<const uint8_t>(raw.data(), w.size()));
  w.u16(crc);
  if (out.size() < 3) return 0;
  const std::size_t chunk =
      cobs_encode(std::span<const uint8_t>(raw.data(), w.size()), out.subspan(1, out.size() - 2));
  if (chunk == 0) return 0;
  out[0] = 0;
  out[1 + chunk] = 0;
  return chunk + 2;
}

bool FrameDecoder::finish_chunk(Frame& out) noexcept {
  std::array<uint8_t, kMaxEncodedChunkSize> raw;
  const auto decoded = cobs_decode(std::span<const uint8_t>(chunk_.data(), size_), raw);
  if (!decoded) {
    ++stats_.cobs_errors;
    return false;
  }
  const std::size_t size = *decoded;
  if (size < 1 + kCrcSize) {
    ++stats_.length_errors;
    return false;
  }
  const std::size_t body_size = size - kCrcSize;
  const uint16_t wire_crc = static_cast<uint16_t>(raw[body_size] | (raw[body_size + 1] << 8));
  if (crc16_ccitt_false(std::span<const uint8_t>(raw.data(), body_size)) != wire_crc) {
    ++stats_.crc_errors;
    return false;
  }
  const uint8_t type = raw[0];
  const std::size_t payload_size = body_size - 1;
  Reader r(std::span<const uint8_t>(raw.data() + 1, payload_size));

  switch (type) {
    case static_cast<uint8_t>(FrameType::kSensor): {
      if (payload_size < kSensorPayloadFixedSize) break;
      SensorFrame s;
      s.seq = r.u32();
      s.rig_time_ns = static_cast<int64_t>(r.u64());
      s.channel_count = r.u8();
      if (!valid_channel_count(s.channel_count) ||
          payload_size != kSensorPayloadFixedSize + 4 * std::size_t{s.channel_count}) {
        break;
      }
      for (std::size_t i = 0; i < s.channel_count; ++i) s.counts[i] = static_cast<int32_t>(r.u32());
      out = s;
      ++stats_.frames_ok;
      return true;
    }
    case static_cast<uint8_t>(FrameType::kActuator): {
      if (payload_size < kActuatorPayloadFixedSize) break;
      ActuatorFrame a;
      a.dut_seq = r.u32();
      a.sensor_seq = r.u32();
      a.channel_count = r.u8();
      if (!valid_channel_count(a.channel_count) ||
          payload_size != kActuatorPayloadFixedSize + 2 * std::size_t{a.channel_count}) {
        break;
      }
      for (std::size_t i = 0; i < a.channel_count; ++i) {
        const auto duty = static_cast<int16_t>(r.u16());
        a.duty_q15[i] = duty < -kDutyQ15Max ? -kDutyQ15Max : duty;
      }
      out = a;
      ++stats_.frames_ok;
      return true;
    }
    case static_cast<uint8_t>(FrameType::kHeartbeat): {
      if (payload_size < 1) break;
      // Version first, so a future heartbeat of another size is reported as a version mismatch.
      Heartbeat h;
      h.protocol_version = r.u8();
      if (h.protocol_version != kProtocolVersion) {
        ++stats_.version_errors;
        return false;
      }
      if (payload_size != kHeartbeatPayloadSize) break;
      const uint8_t role = r.u8();
      if (role != static_cast<uint8_t>(Role::kRig) && role != static_cast<uint8_t>(Role::kDut)) {
        ++stats_.value_errors;
        return false;
      }
      h.role = static_cast<Role>(role);
      h.seq = r.u32();
      h.uptime_ms = r.u32();
      h.plant_id = static_cast<PlantId>(r.u8());  // any value: the receiver judges it
      h.port_table_hash = r.u32();
      out = h;
      ++stats_.frames_ok;
      return true;
    }
    default:
      ++stats_.unknown_type;
      return false;
  }
  ++stats_.length_errors;
  return false;
}

}  // namespace hil::link
