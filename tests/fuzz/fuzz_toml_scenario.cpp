// TOML reader: hil::rig::load_scenario (any bytes as a scenario file), then what the rig does with
// an accepted one before it runs: the events compiled against the rwp's ports and step, the
// criteria resolved, the timeline built in its fixed storage. A ConfigError is the documented
// outcome of a bad file; anything else is a finding.
#include "fuzz_toml.hpp"
#include "hil/rig/fault_timeline.hpp"
#include "hil/rig/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return hil::fuzz::fuzz_toml(data, size, [](const std::string& path) {
    hil::rig::Scenario s = hil::rig::load_scenario(path);
    hil::rig::PlantPorts ports;
    ports.sensors = {"pendulum_angle", "motor_shaft_angle"};
    ports.actuators = {"motor_duty"};
    ports.states = {"theta_rad", "theta_dot_rad_s", "wheel_angle_rad", "wheel_speed_rad_s"};
    const auto events = hil::rig::compile_events(s, ports, 1e-4, true);
    hil::rig::resolve_criteria(s, ports, "angle", "deg");
    hil::rig::FaultTimeline timeline(events, s.seed);
    (void)timeline;
  });
}
