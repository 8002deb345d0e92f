#pragma once
// The port table of a rig (topic hil_ports, type PortTable in monitor/idl/telemetry.idl): its
// plant and what each state, sensor and actuator channel of its telemetry means. The rig publishes
// it once per run; hil-monitor validates it (it arrives over DDS: untrusted) and names the CSV
// columns and its reports with it.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "hil/link/ports.hpp"
#include "hil/monitor/rig_topics.hpp"
#include "hil/monitor/telemetry_sample.hpp"

namespace hil::monitor {

inline constexpr const char* kPortsTopicName = "hil_ports";
// Reliable, transient-local, keep-last 1: the current run's table for monitors started late.
inline constexpr int kPortsHistoryDepth = 1;

struct PortSample {
  FixedString<31> name{};
  FixedString<15> unit{};
  uint8_t kind = 0;  // link::PortKind
  uint8_t width_bits = 0;
  int16_t sign = 1;
  int32_t zero_code = 0;
  double scale = 1.0;
};

struct PortTableSample {
  RigName rig_name{};  // set by the writer if empty
  uint64_t seq = 0;    // set by the writer
  FixedString<31> plant{};
  uint32_t port_table_hash = 0;
  uint8_t state_count = 0, sensor_count = 0, actuator_count = 0;
  uint8_t judged_state = 0;  // index of the state the rig judges (PlantEntry::initial_angle_state)
  std::array<FixedString<31>, kMaxStates> state_names{};
  std::array<PortSample, kMaxSensors> sensors{};
  std::array<PortSample, kMaxActuators> actuators{};
};
static_assert(std::is_trivially_copyable_v<PortTableSample>);

// The table of a plant (the rig builds it from Plant::state_names / sensor_ports / actuator_ports).
// Throws std::invalid_argument naming the plant and the port if a table does not fit the bounds
// or a name is not [A-Za-z0-9_] (what validate() would reject on the monitor's side).
PortTableSample make_port_table(std::string_view plant, uint32_t port_table_hash,
                                std::span<const std::string_view> state_names,
                                std::span<const link::PortDescriptor> sensors,
                                std::span<const link::PortDescriptor> actuators,
                                std::size_t judged_state = 0);

// "" if the table is well formed, else what is wrong (the rig, the member, the allowed values):
// rig name printable without space or comma, counts within the bounds, names non-empty
// [A-Za-z0-9_], units [A-Za-z0-9_/^*.%-], kinds known,
// sign +-1, scale finite and non-zero.
std::string validate(const PortTableSample& t);

// The unit of the value a CSV column / telemetry sample holds for a sensor of this kind: the raw
// code ("count", "code", "lsb"); for an actuator the duty in -1 .. 1 ("1").
std::string_view code_unit(uint8_t kind) noexcept;

// One line describing the table (no comma, no newline), for the CSV comment lines:
// "rig=NAME plant=P hash=0x... states=a;b sensors=NAME:KIND:UNIT:SCALE:ZERO:SIGN;... actuators=..."
std::string describe(const PortTableSample& t);

bool same_ports(const PortTableSample& a, const PortTableSample& b);

}  // namespace hil::monitor
