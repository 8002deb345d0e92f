#include "hil/link/can_codec.hpp"

#include <bit>

#include "hil/link/frame_visit.hpp"

namespace hil::link {
namespace {

// Little-endian helpers over a message's data bytes (bounds checked by the callers).
void put_le(std::array<uint8_t, kCanFdMaxLen>& d, std::size_t pos, uint64_t v, int bytes) noexcept {
  for (int i = 0; i < bytes; ++i)
    d[pos + static_cast<std::size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
}

uint64_t get_le(const std::array<uint8_t, kCanFdMaxLen>& d, std::size_t pos, int bytes) noexcept {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v |= static_cast<uint64_t>(d[pos + static_cast<std::size_t>(i)]) << (8 * i);
  return v;
}

bool valid_channel_count(uint8_t n) noexcept {
  return n >= 1 && n <= kMaxChannels;
}

int16_t clamp_duty(int16_t q) noexcept {
  return q < -kDutyQ15Max ? static_cast<int16_t>(-kDutyQ15Max) : q;
}

// Serial-protocol payload sizes (docs/protocol.md section 5), reused as the FD layouts.
constexpr std::size_t sensor_fd_len(std::size_t n) noexcept {
  return 13 + 4 * n;
}
constexpr std::size_t actuator_fd_len(std::size_t n) noexcept {
  return 9 + 2 * n;
}
constexpr std::size_t kHeartbeatFdLen = 15;

void start(CanMessage& m, uint32_t id, std::size_t len, bool fd) noexcept {
  m.id = id;
  m.fd = fd;
  m.len = static_cast<uint8_t>(fd ? can_fd_padded_len(len) : len);
  m.data.fill(0);
}

// True if every byte from `from` to the end of the message is zero (FD padding).
bool padding_is_zero(const CanMessage& m, std::size_t from) noexcept {
  for (std::size_t i = from; i < m.len; ++i) {
    if (m.data[i] != 0) return false;
  }
  return true;
}

}  // namespace

std::size_t can_messages_for(const Frame& f, CanFormat format) noexcept {
  if (format == CanFormat::kFd) return 1;
  return visit_frame(f, Overloaded{
                            [](const SensorFrame& s) -> std::size_t { return s.channel_count; },
                            [](const ActuatorFrame& a) -> std::size_t { return a.channel_count; },
                            [](const Heartbeat&) -> std::size_t { return 2; },
                        });
}

namespace {

std::size_t encode_sensor(const SensorFrame& s, uint32_t base, bool fd,
                          std::span<CanMessage, kMaxCanMessagesPerFrame> out) noexcept {
  if (!valid_channel_count(s.channel_count)) return 0;
  const std::size_t n = s.channel_count;
  if (fd) {
    CanMessage& m = out[0];
    start(m, base + static_cast<uint32_t>(CanSlot::kSensor0), sensor_fd_len(n), true);
    put_le(m.data, 0, s.seq, 4);
    put_le(m.data, 4, static_cast<uint64_t>(s.rig_time_ns), 8);
    m.data[12] = s.channel_count;
    for (std::size_t i = 0; i < n; ++i)
      put_le(m.data, 13 + 4 * i, static_cast<uint32_t>(s.counts[i]), 4);
    return 1;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t ch = n - 1 - k;  // highest channel first, channel 0 completes
    CanMessage& m = out[k];
    start(m, base + static_cast<uint32_t>(CanSlot::kSensor0) + static_cast<uint32_t>(ch), 8, false);
    put_le(m.data, 0, s.seq, 4);
    put_le(m.data, 4, static_cast<uint32_t>(s.counts[ch]), 4);
  }
  return n;
}

std::size_t encode_actuator(const ActuatorFrame& a, uint32_t base, bool fd,
                            std::span<CanMessage, kMaxCanMessagesPerFrame> out) noexcept {
  if (!valid_channel_count(a.channel_count)) return 0;
  const std::size_t n = a.channel_count;
  if (fd) {
    CanMessage& m = out[0];
    start(m, base + static_cast<uint32_t>(CanSlot::kActuator0), actuator_fd_len(n), true);
    put_le(m.data, 0, a.dut_seq, 4);
    put_le(m.data, 4, a.sensor_seq, 4);
    m.data[8] = a.channel_count;
    for (std::size_t i = 0; i < n; ++i) {
      put_le(m.data, 9 + 2 * i, static_cast<uint16_t>(clamp_duty(a.duty_q15[i])), 2);
    }
    return 1;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t ch = n - 1 - k;
    CanMessage& m = out[k];
    start(m, base + static_cast<uint32_t>(CanSlot::kActuator0) + static_cast<uint32_t>(ch), 8,
          false);
    put_le(m.data, 0, a.sensor_seq, 4);
    put_le(m.data, 4, static_cast<uint16_t>(clamp_duty(a.duty_q15[ch])), 2);
    put_le(m.data, 6, a.dut_seq & 0xFFFFu, 2);
  }
  return n;
}

std::size_t encode_heartbeat(const Heartbeat& h, uint32_t base, bool fd,
                             std::span<CanMessage, kMaxCanMessagesPerFrame> out) noexcept {
  if (h.role != Role::kRig && h.role != Role::kDut) return 0;
  const bool rig = h.role == Role::kRig;
  const uint32_t id =
      base + static_cast<uint32_t>(rig ? CanSlot::kHeartbeatRig : CanSlot::kHeartbeatDut);
  if (fd) {
    CanMessage& m = out[0];
    start(m, id, kHeartbeatFdLen, true);
    m.data[0] = h.protocol_version;
    m.data[1] = static_cast<uint8_t>(h.role);
    put_le(m.data, 2, h.seq, 4);
    put_le(m.data, 6, h.uptime_ms, 4);
    m.data[10] = static_cast<uint8_t>(h.plant_id);
    put_le(m.data, 11, h.port_table_hash, 4);
    return 1;
  }
  // Classic: 8 bytes hold no more than the v1 fields, so the extension goes first and the main
  // message (with the version, checked first by the receiver) completes the heartbeat.
  CanMessage& ext = out[0];
  start(ext,
        base + static_cast<uint32_t>(rig ? CanSlot::kHeartbeatRigExt : CanSlot::kHeartbeatDutExt),
        8, false);
  put_le(ext.data, 0, h.seq & 0xFFFFu, 2);
  ext.data[2] = static_cast<uint8_t>(h.plant_id);
  put_le(ext.data, 4, h.port_table_hash, 4);
  CanMessage& m = out[1];
  start(m, id, 8, false);
  m.data[0] = h.protocol_version;
  m.data[1] = static_cast<uint8_t>(h.role);
  put_le(m.data, 2, h.seq & 0xFFFFu, 2);
  put_le(m.data, 4, h.uptime_ms, 4);
  return 2;
}

}  // namespace

std::size_t encode_can(const Frame& f, const CanMapping& mapping,
                       std::span<CanMessage, kMaxCanMessagesPerFrame> out) noexcept {
  if (!valid_can_id_base(mapping.id_base)) return 0;
  const uint32_t base = mapping.id_base;
  const bool fd = mapping.format == CanFormat::kFd;
  return visit_frame(f,
                     Overloaded{
                         [&](const SensorFrame& s) { return encode_sensor(s, base, fd, out); },
                         [&](const ActuatorFrame& a) { return encode_actuator(a, base, fd, out); },
                         [&](const Heartbeat& h) { return encode_heartbeat(h, base, fd, out); },
                     });
}

uint32_t CanDecoder::SeqExtender::extend(uint16_t lo) noexcept {
  if (!have) {
    have = true;
    last = lo;
    return last;
  }
  const auto delta = static_cast<int16_t>(static_cast<uint16_t>(lo - static_cast<uint16_t>(last)));
  last = static_cast<uint32_t>(static_cast<int64_t>(last) + delta);
  return last;
}

bool CanDecoder::collect(Assembly& a, uint32_t seq, uint32_t channel, int32_t value) noexcept {
  const auto bit = static_cast<uint16_t>(1u << channel);
  // A part continues the frame only if it has the same seq and is below every channel so far.
  const auto lowest = static_cast<uint16_t>(a.mask & (~a.mask + 1u));
  const bool continues = a.active && a.seq == seq && a.mask != 0 && bit < lowest;
  if (!continues) {
    if (a.active) stats_.incomplete += static_cast<uint64_t>(std::popcount(a.mask));
    a = Assembly{};
    a.active = true;
    a.seq = seq;
  }
  a.mask |= bit;
  a.values[channel] = value;
  if (channel != 0) return false;
  const int n = std::bit_width(a.mask);
  a.active = false;
  if (a.mask != static_cast<uint16_t>((1u << n) - 1u)) {
    stats_.incomplete += static_cast<uint64_t>(std::popcount(a.mask));
    return false;
  }
  return true;
}

bool CanDecoder::feed_sensor(const CanMessage& m, uint32_t channel, Frame& out) noexcept {
  if (m.len == kCanClassicMaxLen) {
    const auto seq = static_cast<uint32_t>(get_le(m.data, 0, 4));
    const auto count = static_cast<int32_t>(static_cast<uint32_t>(get_le(m.data, 4, 4)));
    if (!collect(sensor_, seq, channel, count)) return false;
    SensorFrame s;
    s.seq = seq;
    s.channel_count = static_cast<uint8_t>(std::bit_width(sensor_.mask));
    for (std::size_t i = 0; i < s.channel_count; ++i) s.counts[i] = sensor_.values[i];
    out = s;
    return true;
  }
  if (channel != 0 || m.len <= kCanClassicMaxLen) {
    ++stats_.length_errors;
    return false;
  }
  const uint8_t n = m.len > 12 ? m.data[12] : 0;
  if (!valid_channel_count(n) || m.len != can_fd_padded_len(sensor_fd_len(n))) {
    ++stats_.length_errors;
    return false;
  }
  if (!padding_is_zero(m, sensor_fd_len(n))) {
    ++stats_.value_errors;
    return false;
  }
  SensorFrame s;
  s.seq = static_cast<uint32_t>(get_le(m.data, 0, 4));
  s.rig_time_ns = static_cast<int64_t>(get_le(m.data, 4, 8));
  s.channel_count = n;
  for (std::size_t i = 0; i < n; ++i) {
    s.counts[i] = static_cast<int32_t>(static_cast<uint32_t>(get_le(m.data, 13 + 4 * i, 4)));
  }
  out = s;
  return true;
}

bool CanDecoder::feed_actuator(const CanMessage& m, uint32_t channel, Frame& out) noexcept {
  if (m.len == kCanClassicMaxLen) {
    const auto sensor_seq = static_cast<uint32_t>(get_le(m.data, 0, 4));
    const auto duty = clamp_duty(static_cast<int16_t>(static_cast<uint16_t>(get_le(m.data, 4, 2))));
    if (channel == 0) actuator_.dut_seq_lo = static_cast<uint16_t>(get_le(m.data, 6, 2));
    const uint16_t dut_seq_lo = actuator_.dut_seq_lo;
    if (!collect(actuator_, sensor_seq, channel, duty)) return false;
    ActuatorFrame a;
    a.dut_seq = dut_seq_.extend(dut_seq_lo);
    a.sensor_seq = sensor_seq;
    a.channel_count = static_cast<uint8_t>(std::bit_width(actuator_.mask));
    for (std::size_t i = 0; i < a.channel_count; ++i)
      a.duty_q15[i] = static_cast<int16_t>(actuator_.values[i]);
    out = a;
    return true;
  }
  if (channel != 0 || m.len <= kCanClassicMaxLen) {
    ++stats_.length_errors;
    return false;
  }
  const uint8_t n = m.data[8];
  if (!valid_channel_count(n) || m.len != can_fd_padded_len(actuator_fd_len(n))) {
    ++stats_.length_errors;
    return false;
  }
  if (!padding_is_zero(m, actuator_fd_len(n))) {
    ++stats_.value_errors;
    return false;
  }
  ActuatorFrame a;
  a.dut_seq = static_cast<uint32_t>(get_le(m.data, 0, 4));
  a.sensor_seq = static_cast<uint32_t>(get_le(m.data, 4, 4));
  a.channel_count = n;
  for (std::size_t i = 0; i < n; ++i) {
    a.duty_q15[i] =
        clamp_duty(static_cast<int16_t>(static_cast<uint16_t>(get_le(m.data, 9 + 2 * i, 2))));
  }
  out = a;
  return true;
}

void CanDecoder::feed_heartbeat_ext(const CanMessage& m, Role role) noexcept {
  if (m.len != kCanClassicMaxLen) {
    ++stats_.length_errors;
    return;
  }
  if (m.data[3] != 0) {
    ++stats_.value_errors;
    return;
  }
  HeartbeatExt& e = heartbeat_ext_[static_cast<std::size_t>(role)];
  if (e.active) ++stats_.incomplete;  // its main message never came
  e.active = true;
  e.seq_lo = static_cast<uint16_t>(get_le(m.data, 0, 2));
  e.plant_id = static_cast<PlantId>(m.data[2]);  // any value: the receiver judges it
  e.port_table_hash = static_cast<uint32_t>(get_le(m.data, 4, 4));
}

bool CanDecoder::feed_heartbeat(const CanMessage& m, Role role, Frame& out) noexcept {
  // Version first, so another version's heartbeat (v1: one classic message, 12-byte FD) is a
  // version mismatch whatever its size.
  if (m.len == 0) {
    ++stats_.length_errors;
    return false;
  }
  if (m.data[0] != kProtocolVersion) {
    ++stats_.version_errors;
    return false;
  }
  const bool classic = m.len == kCanClassicMaxLen;
  if (!classic && m.len != can_fd_padded_len(kHeartbeatFdLen)) {
    ++stats_.length_errors;
    return false;
  }
  if (m.data[1] != static_cast<uint8_t>(role) ||
      (!classic && !padding_is_zero(m, kHeartbeatFdLen))) {
    ++stats_.value_errors;
    return false;
  }
  Heartbeat h;
  h.protocol_version = m.data[0];
  h.role = role;
  auto& ext = heartbeat_seq_[static_cast<std::size_t>(role)];
  if (classic) {
    const auto seq_lo = static_cast<uint16_t>(get_le(m.data, 2, 2));
    HeartbeatExt& e = heartbeat_ext_[static_cast<std::size_t>(role)];
    if (!e.active || e.seq_lo != seq_lo) {
      stats_.incomplete += e.active ? 2u : 1u;  // this message, and a stale extension
      e.active = false;
      return false;
    }
    e.active = false;
    h.seq = ext.extend(seq_lo);
    h.uptime_ms = static_cast<uint32_t>(get_le(m.data, 4, 4));
    h.plant_id = e.plant_id;
    h.port_table_hash = e.port_table_hash;
  } else {
    h.seq = static_cast<uint32_t>(get_le(m.data, 2, 4));
    h.uptime_ms = static_cast<uint32_t>(get_le(m.data, 6, 4));
    h.plant_id = static_cast<PlantId>(m.data[10]);
    h.port_table_hash = static_cast<uint32_t>(get_le(m.data, 11, 4));
  }
  out = h;
  return true;
}

bool CanDecoder::feed(const CanMessage& m, Frame& out) noexcept {
  ++stats_.messages_in;
  if (m.id < id_base_ || m.id >= id_base_ + kCanIdBlockSize || m.len > kCanFdMaxLen) {
    ++stats_.unknown_id;
    return false;
  }
  const uint32_t slot = m.id - id_base_;
  bool ok = false;
  if (slot < static_cast<uint32_t>(CanSlot::kActuator0)) {
    ok = feed_sensor(m, slot, out);
  } else if (slot < static_cast<uint32_t>(CanSlot::kHeartbeatRig)) {
    ok = feed_actuator(m, slot - static_cast<uint32_t>(CanSlot::kActuator0), out);
  } else if (slot == static_cast<uint32_t>(CanSlot::kHeartbeatRig)) {
    ok = feed_heartbeat(m, Role::kRig, out);
  } else if (slot == static_cast<uint32_t>(CanSlot::kHeartbeatDut)) {
    ok = feed_heartbeat(m, Role::kDut, out);
  } else if (slot == static_cast<uint32_t>(CanSlot::kHeartbeatRigExt)) {
    feed_heartbeat_ext(m, Role::kRig);
  } else if (slot == static_cast<uint32_t>(CanSlot::kHeartbeatDutExt)) {
    feed_heartbeat_ext(m, Role::kDut);
  } else {
    ++stats_.unknown_id;
  }
  if (ok) ++stats_.frames_ok;
  return ok;
}

}  // namespace hil::link
