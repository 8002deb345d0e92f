#pragma once
// Protocol v2 frames <-> CAN / CAN FD messages ("CAN mapping", docs/protocol.md, and
// docs/hil.dbc, docs/hil_fd.dbc). Pure code: no socket, no Linux header, so it is tested on any
// host.
//
// Identifiers: a block of 32 standard (11-bit) IDs from a base that is a multiple of 32:
//   base+0..11 sensor (rig -> DUT; classic: one message per channel), base+12..23 actuator
//   (DUT -> rig; classic: one per channel), base+24 heartbeat of the rig, base+25 heartbeat of the
//   DUT, base+26/27 heartbeat extension of the rig/DUT (classic only: plant id and port-table
//   hash), base+28..31 reserved (counted as unknown IDs).
// Layout is chosen by the message length: 8 bytes = classic layout, > 8 bytes = CAN FD layout
// (the serial protocol's payload without type byte and CRC, zero-padded to a CAN FD length).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hil/link/frames.hpp"

namespace hil::link {

inline constexpr uint32_t kCanIdBaseDefault = 0x100;
inline constexpr uint32_t kCanIdBlockSize = 32;
inline constexpr uint32_t kCanSffMaxId = 0x7FF;
inline constexpr std::size_t kCanClassicMaxLen = 8;
inline constexpr std::size_t kCanFdMaxLen = 64;
// A classic sensor/actuator frame takes one message per channel, a classic heartbeat two.
inline constexpr std::size_t kMaxCanMessagesPerFrame = kMaxChannels;

// Offsets of the IDs from the base.
enum class CanSlot : uint8_t {
  kSensor0 = 0,                                            // + channel (classic); whole frame (FD)
  kActuator0 = static_cast<uint8_t>(kMaxChannels),         // + channel (classic); whole frame (FD)
  kHeartbeatRig = static_cast<uint8_t>(2 * kMaxChannels),  // 24
  kHeartbeatDut = kHeartbeatRig + 1,
  kHeartbeatRigExt = kHeartbeatRig + 2,  // classic only: plant_id, port_table_hash
  kHeartbeatDutExt = kHeartbeatRig + 3,
};
static_assert(static_cast<uint32_t>(CanSlot::kHeartbeatDutExt) < kCanIdBlockSize);

enum class CanFormat : uint8_t { kClassic, kFd };

// One CAN message as the codec sees it: an 11-bit ID, 0..64 data bytes, FD or not.
struct CanMessage {
  uint32_t id = 0;
  uint8_t len = 0;
  bool fd = false;
  std::array<uint8_t, kCanFdMaxLen> data{};
};

struct CanMapping {
  uint32_t id_base = kCanIdBaseDefault;
  CanFormat format = CanFormat::kClassic;
};

// True if `id_base` is a multiple of 32 and the block fits the 11-bit ID space.
constexpr bool valid_can_id_base(uint32_t id_base) noexcept {
  return id_base % kCanIdBlockSize == 0 && id_base + kCanIdBlockSize - 1 <= kCanSffMaxId;
}

// Smallest CAN FD data length (0..8, 12, 16, 20, 24, 32, 48, 64) >= len; 0 if len > 64.
constexpr std::size_t can_fd_padded_len(std::size_t len) noexcept {
  if (len <= 8) return len;
  constexpr std::array<std::size_t, 7> kSizes{12, 16, 20, 24, 32, 48, 64};
  for (const std::size_t s : kSizes) {
    if (len <= s) return s;
  }
  return 0;
}

// Messages one frame needs: classic sensor/actuator = channel_count, classic heartbeat 2, FD 1.
std::size_t can_messages_for(const Frame& f, CanFormat format) noexcept;

// Encodes `f` into out[0..k), k returned, in the order they must be sent (classic multi-channel
// frames: highest channel first, channel 0 last, which completes the frame at the receiver; classic
// heartbeat: the extension first, the main message last). Returns 0 if the frame is invalid
// (channel_count outside 1..kMaxChannels, heartbeat role not rig/DUT) or the base is invalid.
// Classic CAN does not carry SensorFrame::rig_time_ns and carries only the low 16 bits of
// ActuatorFrame::dut_seq and Heartbeat::seq (the decoder extends them). RT-safe.
std::size_t encode_can(const Frame& f, const CanMapping& mapping,
                       std::span<CanMessage, kMaxCanMessagesPerFrame> out) noexcept;

// Receiver counters; every message that is not part of a delivered frame counts exactly once.
struct CanDecodeStats {
  uint64_t messages_in = 0;     // every message fed
  uint64_t frames_ok = 0;       // frames delivered
  uint64_t unknown_id = 0;      // ID outside the block or a reserved slot (base+28..31)
  uint64_t length_errors = 0;   // length fits neither layout, channel_count outside 1..kMaxChannels
  uint64_t version_errors = 0;  // heartbeat protocol_version != 2 (checked before the length)
  uint64_t value_errors = 0;    // heartbeat role does not match its ID, padding not zero
  uint64_t incomplete = 0;      // classic parts of a frame whose other parts never came

  uint64_t errors() const noexcept {
    return unknown_id + length_errors + version_errors + value_errors + incomplete;
  }
};

// Reassembles frames from messages. Fixed state, no allocation. RT-safe.
class CanDecoder {
 public:
  explicit CanDecoder(uint32_t id_base = kCanIdBaseDefault) noexcept : id_base_(id_base) {}

  // Feeds one message; true (and `out` set) when it completes a frame.
  bool feed(const CanMessage& m, Frame& out) noexcept;

  const CanDecodeStats& stats() const noexcept { return stats_; }
  uint32_t id_base() const noexcept { return id_base_; }

 private:
  // A classic sensor or actuator frame being collected: channels arrive from the highest down.
  struct Assembly {
    bool active = false;
    uint32_t seq = 0;   // SensorFrame::seq / ActuatorFrame::sensor_seq shared by the parts
    uint16_t mask = 0;  // channels received
    uint16_t dut_seq_lo = 0;
    std::array<int32_t, kMaxChannels> values{};
  };
  // Extends a 16-bit wire counter to 32 bits relative to the previous value (modular nearest).
  struct SeqExtender {
    bool have = false;
    uint32_t last = 0;
    uint32_t extend(uint16_t lo) noexcept;
  };

  bool feed_sensor(const CanMessage& m, uint32_t channel, Frame& out) noexcept;
  bool feed_actuator(const CanMessage& m, uint32_t channel, Frame& out) noexcept;
  // A classic heartbeat extension waiting for its main message.
  struct HeartbeatExt {
    bool active = false;
    uint16_t seq_lo = 0;
    PlantId plant_id = PlantId::kUndeclared;
    uint32_t port_table_hash = 0;
  };
  static_assert(kMaxChannels <= 16, "Assembly::mask holds one bit per channel");

  bool feed_heartbeat(const CanMessage& m, Role role, Frame& out) noexcept;
  void feed_heartbeat_ext(const CanMessage& m, Role role) noexcept;
  // Collects one classic part; true when channel 0 completed a frame (values in `a`).
  bool collect(Assembly& a, uint32_t seq, uint32_t channel, int32_t value) noexcept;

  uint32_t id_base_;
  CanDecodeStats stats_{};
  Assembly sensor_{}, actuator_{};
  SeqExtender dut_seq_{};
  std::array<SeqExtender, 2> heartbeat_seq_{};   // by role
  std::array<HeartbeatExt, 2> heartbeat_ext_{};  // by role
};

}  // namespace hil::link
