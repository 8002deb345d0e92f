#pragma once
// DUT wire protocol v2: the messages exchanged between the rig and the device under test.
// The byte layout on the wire is defined in docs/protocol.md and implemented in frame_codec.hpp
// (serial) and can_codec.hpp (CAN). Dispatch on a Frame with hil::link::visit_frame
// (frame_visit.hpp), one handler per type.

#include <array>
#include <cstddef>
#include <cstdint>
#include <variant>

#include "hil/link/ports.hpp"

namespace hil::link {

// v2: 12 channels (v1: 4), heartbeat carries plant_id and port_table_hash.
inline constexpr uint8_t kProtocolVersion = 2;
// Sensor channels per sensor frame / duties per actuator frame. The two-wheeled robot needs 9
// (2 wheel encoders, 6 MPU6050 axes, a battery ADC); the rest is headroom.
inline constexpr std::size_t kMaxChannels = 12;

enum class FrameType : uint8_t { kSensor = 0x01, kActuator = 0x02, kHeartbeat = 0x03 };
enum class Role : uint8_t { kRig = 0, kDut = 1 };

// Rig -> DUT: one sample of the emulated sensors.
struct SensorFrame {
  uint32_t seq = 0;         // increments by 1 per sensor frame, wraps at 2^32
  int64_t rig_time_ns = 0;  // rig CLOCK_MONOTONIC when sampled
  uint8_t channel_count =
      0;  // 1..kMaxChannels; channels >= channel_count are not sent (decode as 0)
  std::array<int32_t, kMaxChannels> counts{};  // codes as declared by the plant's ports.hpp table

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

// Both directions, every 100 ms: liveness, protocol version and the port contract.
struct Heartbeat {
  uint8_t protocol_version = kProtocolVersion;
  Role role = Role::kRig;
  uint32_t seq = 0;        // sender's heartbeat counter, +1 per heartbeat, wraps
  uint32_t uptime_ms = 0;  // sender's time since start, wraps
  // The plant the sender is built for and hil::link::port_table_hash of its port tables; 0 = not
  // declared. Any value is carried; judging it is the receiver's business.
  PlantId plant_id = PlantId::kUndeclared;
  uint32_t port_table_hash = 0;

  bool operator==(const Heartbeat&) const = default;
};

using Frame = std::variant<SensorFrame, ActuatorFrame, Heartbeat>;

inline constexpr int16_t kDutyQ15Max = 32767;

// Clamps to [-1, 1] and rounds to nearest (NaN -> 0). RT-safe.
int16_t duty_to_q15(double duty) noexcept;
// q / 32767; -32768 (outside the wire range) is treated as -1. RT-safe.
double duty_from_q15(int16_t q) noexcept;

}  // namespace hil::link
