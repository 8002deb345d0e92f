#pragma once
// DUT wire protocol v1: the messages exchanged between the rig and the device under test.
// The byte layout on the wire is defined in docs/protocol.md and implemented in frame_codec.hpp.

#include <array>
#include <cstddef>
#include <cstdint>
#include <variant>

namespace hil::link {

inline constexpr uint8_t kProtocolVersion = 1;
// Encoders per sensor frame / duties per actuator frame.
inline constexpr std::size_t kMaxChannels = 4;

enum class FrameType : uint8_t { kSensor = 0x01, kActuator = 0x02, kHeartbeat = 0x03 };
enum class Role : uint8_t { kRig = 0, kDut = 1 };

// Rig -> DUT: one sample of the emulated sensors.
struct SensorFrame {
  uint32_t seq = 0;         // increments by 1 per sensor frame, wraps at 2^32
  int64_t rig_time_ns = 0;  // rig CLOCK_MONOTONIC when sampled
  uint8_t channel_count =
      0;  // 1..kMaxChannels; channels >= channel_count are not sent (decode as 0)
  std::array<int32_t, kMaxChannels> counts{};  // wrapping int32 encoder counts

  bool operator==(const SensorFrame&) const = default;
};

// DUT -> rig: actuator commands computed from one sensor frame.
struct ActuatorFrame {
  uint32_t dut_seq = 0;     // DUT's own counter, +1 per actuator frame, wraps
  uint32_t sensor_seq = 0;  // seq of the SensorFrame this output was computed from
  uint8_t channel_count =
      0;  // 1..kMaxChannels; channels >= channel_count are not sent (decode as 0)
  std::array<int16_t, kMaxChannels> duty_q15{};  // duty * 32767, range [-32767, 32767]

  bool operator==(const ActuatorFrame&) const = default;
};

// Both directions, every 100 ms: liveness and protocol version.
struct Heartbeat {
  uint8_t protocol_version = kProtocolVersion;
  Role role = Role::kRig;
  uint32_t seq = 0;        // sender's heartbeat counter, +1 per heartbeat, wraps
  uint32_t uptime_ms = 0;  // sender's time since start, wraps

  bool operator==(const Heartbeat&) const = default;
};

using Frame = std::variant<SensorFrame, ActuatorFrame, Heartbeat>;

inline constexpr int16_t kDutyQ15Max = 32767;

// Clamps to [-1, 1] and rounds to nearest (NaN -> 0). RT-safe.
int16_t duty_to_q15(double duty) noexcept;
// q / 32767; -32768 (outside the wire range) is treated as -1. RT-safe.
double duty_from_q15(int16_t q) noexcept;

}  // namespace hil::link
