#pragma once
// A validation scenario (docs/scenarios.md): a TOML file naming the plant, its preset and initial
// state, the DUT, the run, a timeline of rig-side faults and the criteria of the verdict. Read
// strictly: an unknown key or a value out of range is a ConfigError naming file, key and range,
// and nothing runs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hil/plant/plant.hpp"
#include "hil/rig/criteria.hpp"
#include "hil/rig/fault_timeline.hpp"

namespace hil::rig {

// One [[event]] as written: times in seconds, the channel by its port name. Compiled against the
// plant (compile_events) once the plant exists.
struct ScenarioEvent {
  FaultKind kind = FaultKind::kSensorOffset;
  std::string key;  // "event[2]", for error messages
  double at_s = 0;
  double duration_s = -1;  // -1: to the end of the run
  std::string channel;     // port name; "" = every actuator (actuator faults)
  std::optional<double> value;
  uint32_t count = 0, of = 0;
  double delay_ms = 0;
  LinkDirection direction = LinkDirection::kBoth;
  bool hang_up = false;     // link_down: the pty hung up too (PtyHangup)
  double hold_s = 0.01;     // duty_prbs: how long each bit is held
  std::string description;  // for reports: "sensor_offset on pendulum_angle: +40 counts, 2-3 s"
};

struct Scenario {
  std::string file, name, description;
  std::string plant = "rwp", preset;  // preset: a path (relative to the scenario file) or ""
  std::optional<double> initial_angle_deg, duration_s, plant_rate_hz;
  // The trace (report, --trace-csv) every this many seconds exactly; unset: as many points as
  // fit (RunTrace::kCapacity) over the run.
  std::optional<double> trace_period_s;
  // The DUT: the same settings as hil-rig's options (the command line overrides them, so one
  // suite runs against hil-fw and against a board).
  std::optional<std::string> dut_cmd, link, device, can_iface;
  uint64_t seed = 1;
  std::vector<ScenarioEvent> events;
  std::vector<CriterionSpec> criteria;
};

// Reads and checks a scenario file. Throws rt::ConfigError.
Scenario load_scenario(const std::string& file);

// The events against the plant's ports and step: channel names to indices, times to steps.
// Throws rt::ConfigError (naming the scenario file and the event's key) for an unknown channel,
// a fault the link cannot carry (corrupt bytes and garbage need a byte stream: serial) or a
// delay longer than the storage.
struct PlantPorts {
  std::vector<std::string> sensors, actuators, states;
  std::vector<std::string> loads;                // Plant::disturbance_names
  std::vector<plant::ParameterPort> parameters;  // Plant::parameters (names are static)
};
std::vector<FaultEvent> compile_events(const Scenario& s, const PlantPorts& ports,
                                       double plant_step_s, bool byte_stream_link);
// state names in criteria.quantity resolved (state_index) and descriptions written.
void resolve_criteria(Scenario& s, const PlantPorts& ports, const std::string& judged_name,
                      const std::string& judged_unit);

// The criteria a run without a scenario is judged on (the plant's registry entry): the judged
// quantity within `threshold` (report unit) over the second half of the run.
std::vector<CriterionSpec> default_criteria(double duration_s, double threshold);

}  // namespace hil::rig
