#include "hil/monitor/port_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "hil/link/frames.hpp"

namespace hil::monitor {

static_assert(kMaxSensors == link::kMaxChannels && kMaxActuators == link::kMaxChannels,
              "telemetry carries every channel of a frame (link::kMaxChannels)");

namespace {

bool name_char(char c) noexcept {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}
// Rig names are free text on the rig's side (--rig-name); here only what keeps a CSV comment line
// one unambiguous cell: printable, no space, no comma.
bool rig_char(char c) noexcept {
  return c > ' ' && c <= '~' && c != ',';
}
bool unit_char(char c) noexcept {
  return name_char(c) || std::strchr("/^*.%-", c) != nullptr;
}

// "" or the reason; bound: the IDL string bound.
template <bool (*Allowed)(char)>
std::string check_text(std::string_view what, std::string_view s, std::size_t bound,
                       std::string_view allowed) {
  if (s.empty()) return fmt::format("{} is empty", what);
  if (s.size() > bound) return fmt::format("{} '{}' is longer than {}", what, s, bound);
  if (!std::all_of(s.begin(), s.end(), Allowed))
    return fmt::format("{} '{}' has characters outside {}", what, s, allowed);
  return "";
}

std::string check_name(std::string_view what, std::string_view s, std::size_t bound) {
  return check_text<name_char>(what, s, bound, "[A-Za-z0-9_]");
}

PortSample to_sample(const link::PortDescriptor& p) {
  PortSample s;
  set_fixed(s.name, p.name);
  set_fixed(s.unit, p.unit);
  s.kind = static_cast<uint8_t>(p.kind);
  s.width_bits = p.width_bits;
  s.sign = p.sign;
  s.zero_code = p.zero_code;
  s.scale = p.scale;
  return s;
}

std::string check_port(std::string_view what, const PortSample& p, bool actuator) {
  std::string e = check_name(fmt::format("{} name", what), view(p.name), 31);
  if (e.empty())
    e = check_text<unit_char>(fmt::format("{} '{}' unit", what, view(p.name)), view(p.unit), 15,
                              "[A-Za-z0-9_/^*.%-]");
  if (!e.empty()) return e;
  const auto kind = static_cast<link::PortKind>(p.kind);
  const bool known =
      actuator ? kind == link::PortKind::kPwmDuty
               : (kind == link::PortKind::kQuadratureCounts || kind == link::PortKind::kAdcCode ||
                  kind == link::PortKind::kImuRegister || kind == link::PortKind::kDigitalInputs);
  if (!known)
    return fmt::format(
        "{} '{}' kind {}: allowed {}", what, view(p.name), p.kind,
        actuator ? "4 (PWM duty)" : "1..3, 5 (quadrature, ADC, IMU, digital inputs)");
  if (p.sign != 1 && p.sign != -1)
    return fmt::format("{} '{}' sign {}: allowed -1 or 1", what, view(p.name), p.sign);
  if (!std::isfinite(p.scale) || p.scale == 0)
    return fmt::format("{} '{}' scale {}: allowed finite, non-zero", what, view(p.name), p.scale);
  if (p.width_bits < 1 || p.width_bits > 32)
    return fmt::format("{} '{}' width_bits {}: allowed 1..32", what, view(p.name), p.width_bits);
  return "";
}

void append_ports(std::string& out, std::string_view key, const PortSample* ports, std::size_t n) {
  out += fmt::format(" {}=", key);
  for (std::size_t i = 0; i < n; ++i) {
    const PortSample& p = ports[i];
    out += fmt::format("{}{}:{}:{}:{}:{}:{}", i == 0 ? "" : ";", view(p.name), p.kind, view(p.unit),
                       p.scale, p.zero_code, p.sign);
  }
}

}  // namespace

PortTableSample make_port_table(std::string_view plant, uint32_t port_table_hash,
                                std::span<const std::string_view> state_names,
                                std::span<const link::PortDescriptor> sensors,
                                std::span<const link::PortDescriptor> actuators,
                                std::size_t judged_state) {
  if (sensors.size() > kMaxSensors || actuators.size() > kMaxActuators) {
    throw std::invalid_argument(fmt::format(
        "plant {}: {} sensor and {} actuator ports; telemetry carries at most {} and {}", plant,
        sensors.size(), actuators.size(), kMaxSensors, kMaxActuators));
  }
  PortTableSample t;
  set_fixed(t.plant, plant);
  t.port_table_hash = port_table_hash;
  // Telemetry carries the first kMaxStates states (RigLoop::make_sample): name those.
  t.state_count = static_cast<uint8_t>(std::min(state_names.size(), kMaxStates));
  t.judged_state = static_cast<uint8_t>(std::min<std::size_t>(judged_state, 255));
  for (std::size_t i = 0; i < t.state_count; ++i) set_fixed(t.state_names[i], state_names[i]);
  t.sensor_count = static_cast<uint8_t>(sensors.size());
  for (std::size_t i = 0; i < sensors.size(); ++i) t.sensors[i] = to_sample(sensors[i]);
  t.actuator_count = static_cast<uint8_t>(actuators.size());
  for (std::size_t i = 0; i < actuators.size(); ++i) t.actuators[i] = to_sample(actuators[i]);
  set_fixed(t.rig_name, "rig");  // checked like a received table; the writer sets the real name
  std::string e = validate(t);
  if (!e.empty()) throw std::invalid_argument(fmt::format("plant {}: {}", plant, e));
  t.rig_name = {};
  return t;
}

std::string validate(const PortTableSample& t) {
  std::string e = check_text<rig_char>("rig_name", view(t.rig_name), kMaxRigNameLength,
                                       "printable ASCII without space and comma");
  if (!e.empty()) return "hil_ports: " + e;
  const auto rig = view(t.rig_name);
  const auto fail = [&](const std::string& what) {
    return fmt::format("hil_ports of rig {}: {}", rig, what);
  };
  e = check_name("plant", view(t.plant), 31);
  if (!e.empty()) return fail(e);
  if (t.state_count > kMaxStates || t.sensor_count > kMaxSensors ||
      t.actuator_count > kMaxActuators) {
    return fail(fmt::format(
        "state_count {}, sensor_count {}, actuator_count {}: allowed 0..{}, 0..{}, 0..{}",
        t.state_count, t.sensor_count, t.actuator_count, kMaxStates, kMaxSensors, kMaxActuators));
  }
  if (t.state_count > 0 && t.judged_state >= t.state_count) {
    return fail(fmt::format("judged_state {}: allowed 0..{} (a state of the table)", t.judged_state,
                            t.state_count - 1));
  }
  for (std::size_t i = 0; i < t.state_count; ++i) {
    e = check_name(fmt::format("state {} name", i), view(t.state_names[i]), 31);
    if (!e.empty()) return fail(e);
  }
  for (std::size_t i = 0; i < t.sensor_count; ++i) {
    e = check_port(fmt::format("sensor {}", i), t.sensors[i], false);
    if (!e.empty()) return fail(e);
  }
  for (std::size_t i = 0; i < t.actuator_count; ++i) {
    e = check_port(fmt::format("actuator {}", i), t.actuators[i], true);
    if (!e.empty()) return fail(e);
  }
  return "";
}

std::string_view code_unit(uint8_t kind) noexcept {
  switch (static_cast<link::PortKind>(kind)) {
    case link::PortKind::kQuadratureCounts:
      return "count";
    case link::PortKind::kAdcCode:
      return "code";
    case link::PortKind::kImuRegister:
      return "lsb";
    case link::PortKind::kPwmDuty:
      return "1";
    case link::PortKind::kDigitalInputs:
      return "bits";
  }
  return "?";
}

std::string describe(const PortTableSample& t) {
  std::string out = fmt::format("rig={} plant={} hash={:#010x} states=", view(t.rig_name),
                                view(t.plant), t.port_table_hash);
  for (std::size_t i = 0; i < t.state_count; ++i)
    out += fmt::format("{}{}", i == 0 ? "" : ";", view(t.state_names[i]));
  append_ports(out, "sensors", t.sensors.data(), t.sensor_count);
  append_ports(out, "actuators", t.actuators.data(), t.actuator_count);
  return out;
}

bool same_ports(const PortTableSample& a, const PortTableSample& b) {
  return describe(a) == describe(b);
}

}  // namespace hil::monitor
