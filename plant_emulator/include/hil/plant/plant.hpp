#pragma once
// A plant as a system with declared inputs (PWM duties), state and outputs (sensor codes). The
// rig loop drives any plant through this interface: set_actuators -> step (repeatedly) ->
// read_sensors. What each sensor and actuator channel means is declared in its port tables
// (hil/link/ports.hpp: the wire contract with the DUT).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string_view>

#include "hil/link/ports.hpp"
#include "hil/plant/plant_snapshot.hpp"

namespace hil::plant {

// A parameter a scenario may change during a run: its name with unit, as the preset spells it,
// and the values it may take.
struct ParameterPort {
  std::string_view name;
  double min, max;
};

// A scenario's parameter value, or the preset's when NaN (Plant::set_parameters).
inline double parameter_or_preset(double value, double preset) noexcept {
  return std::isnan(value) ? preset : value;
}

class Plant {
 public:
  virtual ~Plant() = default;

  virtual std::string_view name() const noexcept = 0;
  // Names of the state components with units, e.g. "theta_rad"; same order as state().
  virtual std::span<const std::string_view> state_names() const noexcept = 0;
  virtual std::size_t actuator_count() const noexcept = 0;  // PWM duty inputs
  virtual std::size_t sensor_count() const noexcept = 0;    // sensor channels
  // The declared ports, in channel order (sensor_ports().size() == sensor_count(),
  // actuator_ports().size() == actuator_count()). Built from the preset (encoder resolution, ADC
  // range, IMU full scale); valid as long as the plant.
  virtual std::span<const link::PortDescriptor> sensor_ports() const noexcept = 0;
  virtual std::span<const link::PortDescriptor> actuator_ports() const noexcept = 0;

  // RT-safe. duty in [-1, 1] per actuator (the H-bridge clamps). Extra entries are ignored, missing
  // ones leave that actuator unchanged.
  virtual void set_actuators(std::span<const double> duty) noexcept = 0;
  // RT-safe. One fixed-step RK4 step of dt_s, actuator inputs held (zero-order hold). dt_s <= 0 or
  // non-finite is ignored.
  virtual void step(double dt_s) noexcept = 0;
  // RT-safe. The sensor codes in port order (sensor_ports()[i].to_physical(codes[i]) is the
  // measured quantity); writes min(codes.size(), sensor_count()) entries.
  virtual void read_sensors(std::span<int32_t> codes) const noexcept = 0;
  // RT-safe view of the current state (valid until the next step/reset).
  virtual std::span<const double> state() const noexcept = 0;
  virtual double time_s() const noexcept = 0;
  // Setup-time: sets the state, time to 0 and all duties to 0. Throws std::invalid_argument if x0
  // has the wrong size or a non-finite entry.
  virtual void reset(std::span<const double> x0) = 0;

  // External loads a scenario applies (docs/scenarios.md "Disturbances"), in the plant's own
  // coordinates, names with units ("pendulum_torque_Nm"): held like the duties until changed,
  // 0 after reset(). RT-safe; extra entries are ignored, missing ones leave that load unchanged,
  // a non-finite one is ignored.
  virtual std::span<const std::string_view> disturbance_names() const noexcept { return {}; }
  virtual void set_disturbances(std::span<const double> /*loads*/) noexcept {}
  // Parameters a scenario may change during a run (docs/scenarios.md "Parameter changes"), named
  // with units like the preset's keys ("supply_V", "pivot_friction_Nms"): each value replaces the
  // preset's while it is finite; NaN restores the preset's. The state is continuous across a
  // change (a payload is taken on at the pendulum's speed). RT-safe; extra entries are ignored,
  // missing ones leave that parameter unchanged; reset() restores the preset's values. A value
  // outside the port's [min, max] is the caller's error (the scenario loader refuses it).
  virtual std::span<const ParameterPort> parameters() const noexcept { return {}; }
  virtual void set_parameters(std::span<const double> /*values*/) noexcept {}

  // The integration step the plant's configuration asks for (1 / rate_hz); 0 = no preference.
  virtual double nominal_step_s() const noexcept { return 0.0; }

  // Continuous dynamics, for offline tools (linearisation). Inputs are the actuator duties before
  // the H-bridge's saturation and dead zone (which are applied). x has state().size() entries,
  // duty input_count(), dx state().size(). Returns false if the plant does not expose its
  // dynamics or the sizes are wrong.
  virtual std::size_t input_count() const noexcept { return 0; }
  virtual bool evaluate_derivative(std::span<const double> /*x*/, std::span<const double> /*duty*/,
                                   std::span<double> /*dx*/) const noexcept {
    return false;
  }
  // Total mechanical (plus stored elastic/magnetic) energy of the present state, J; NaN if the
  // plant does not define it.
  virtual double energy_J() const noexcept { return std::numeric_limits<double>::quiet_NaN(); }
  // Snapshot and replay of a run. Setup-time (allocates): storage for this plant's mutable data
  // (holding the present data); nullptr if the plant has no snapshot.
  virtual std::unique_ptr<PlantSnapshot> make_snapshot() const { return nullptr; }
  // RT-safe, allocation-free: copy the mutable data into / out of a snapshot of this plant's
  // model (any plant sharing the model). False, and nothing changed, for another model's snapshot.
  virtual bool save_snapshot(PlantSnapshot& /*snapshot*/) const noexcept { return false; }
  virtual bool restore_snapshot(const PlantSnapshot& /*snapshot*/) noexcept { return false; }
};

// A scalar of the plant's state that a run is judged on (e.g. the angle from upright), in the unit
// of its JudgedQuantity. RT-safe.
using JudgedFn = double (*)(const Plant&) noexcept;

}  // namespace hil::plant
