#pragma once
// Declared ports: what each channel of a sensor frame and of an actuator frame means (the wire
// contract between a plant and a DUT built for it). A plant declares its tables; the codec, the
// report, telemetry and docs/protocol.md use them; the heartbeat carries the plant id and a hash of
// the tables so that a DUT built for another plant (or another port layout) is refused.
// Pure: no heap, no exceptions, usable in a microcontroller build.
#include <bit>
#include <cstdint>
#include <span>
#include <string_view>

namespace hil::link {

// Which plant a frame stream belongs to (carried in the heartbeat; 0 = not declared).
enum class PlantId : uint8_t {
  kUndeclared = 0,
  kReactionWheelPendulum = 1,
  kCartPendulum = 2,
  kTwoWheeledRobot = 3,
};

enum class PortKind : uint8_t {
  kQuadratureCounts = 1,  // wrapping int32 encoder count (x4 decoding)
  kAdcCode = 2,           // unsigned ADC code, 0 .. 2^width_bits - 1
  kImuRegister = 3,       // signed 16-bit IMU output register
  kPwmDuty = 4,           // actuator: duty in Q15, -32767 .. 32767 (= -1 .. 1)
  kDigitalInputs = 5,     // bit field, bit i = 1 while digital input i is active (limit switches)
};

// physical value [unit] = sign * (code - zero_code) * scale
struct PortDescriptor {
  std::string_view name;  // with the unit it is scaled to, e.g. "pendulum_angle" -> "rad"
  PortKind kind = PortKind::kQuadratureCounts;
  uint8_t width_bits = 32;   // significant bits on the wire
  std::string_view unit;     // physical unit after scaling: "rad", "m", "m/s^2", "rad/s", "V", "1"
  double scale = 1.0;        // unit per code
  int32_t zero_code = 0;     // code at physical zero
  int8_t sign = 1;           // +1 or -1
  std::string_view meaning;  // zero point and positive direction in words (docs, reports)

  constexpr double to_physical(int32_t code) const noexcept {
    return static_cast<double>(sign) * (static_cast<double>(code) - zero_code) * scale;
  }
};

namespace detail {
constexpr uint32_t fnv1a(uint32_t h, uint8_t byte) noexcept {
  return (h ^ byte) * 16777619u;
}
constexpr uint32_t fnv1a(uint32_t h, std::string_view s) noexcept {
  for (const char c : s) h = fnv1a(h, static_cast<uint8_t>(c));
  return fnv1a(h, 0);  // terminator: "ab"+"c" != "a"+"bc"
}
constexpr uint32_t fnv1a_u64(uint32_t h, uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) h = fnv1a(h, static_cast<uint8_t>(v >> (8 * i)));
  return h;
}
constexpr uint32_t fnv1a(uint32_t h, const PortDescriptor& p) noexcept {
  h = fnv1a(h, p.name);
  h = fnv1a(h, static_cast<uint8_t>(p.kind));
  h = fnv1a(h, p.width_bits);
  h = fnv1a(h, p.unit);
  h = fnv1a_u64(h, std::bit_cast<uint64_t>(p.scale));
  h = fnv1a_u64(h, static_cast<uint64_t>(static_cast<int64_t>(p.zero_code)));
  return fnv1a(h, static_cast<uint8_t>(p.sign));
}
}  // namespace detail

// FNV-1a (32 bit) over the plant id and every field of both tables except `meaning` (words may
// change without changing the contract). Never 0 for a declared plant.
constexpr uint32_t port_table_hash(PlantId plant, std::span<const PortDescriptor> sensors,
                                   std::span<const PortDescriptor> actuators) noexcept {
  uint32_t h = 2166136261u;
  h = detail::fnv1a(h, static_cast<uint8_t>(plant));
  h = detail::fnv1a(h, static_cast<uint8_t>(sensors.size()));
  for (const auto& p : sensors) h = detail::fnv1a(h, p);
  h = detail::fnv1a(h, static_cast<uint8_t>(actuators.size()));
  for (const auto& p : actuators) h = detail::fnv1a(h, p);
  return h == 0 ? 1u : h;
}

}  // namespace hil::link
