#pragma once
// Offline closed-loop simulation, faster than real time: a plant stepped at its nominal rate with
// the reference controller of firmware/core in the loop (sampling the plant's sensors and updating
// at its own control period, its output held in between), CSV out.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hil/plant/plant.hpp"

namespace hil::model {

// What runs on the DUT, seen from the simulation: sensors in, duties out.
class LoopController {
 public:
  virtual ~LoopController() = default;
  virtual std::string_view name() const noexcept = 0;
  virtual double control_period_s() const noexcept = 0;
  // RT-safe. Newest sensor values (Plant::read_sensors layout).
  virtual void on_sensors(std::span<const std::int32_t> sensors) noexcept = 0;
  // RT-safe. One control period; returns the duty for actuator 0.
  virtual double update() noexcept = 0;
};

// The firmware controller that belongs to a plant ("rwp": RwpLqrController, "cart_pendulum":
// CartPendulumController, "two_wheeled_robot": RobotBalanceController), configured from the plant's
// parameters (encoder resolution, ADC calibration). control_period_s <= 0 keeps the default.
// Throws std::invalid_argument for a plant without a reference controller.
std::unique_ptr<LoopController> make_reference_controller(const plant::Plant& plant,
                                                          double control_period_s = 0.0);

struct SimOptions {
  double duration_s = 5.0;
  double step_s = 0.0;              // 0 = the plant's nominal step
  std::size_t csv_decimation = 10;  // one CSV row every this many plant steps
};

struct SimResult {
  std::size_t steps = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double sim_seconds_per_wall_second = 0.0;
  double max_abs_balance_angle_rad = 0.0;
  double final_balance_angle_rad = 0.0;
  std::vector<double> final_state;
};

// Runs the loop; writes "time_s,<state names>,duty,<sensor names>" rows to csv if non-null.
SimResult run_closed_loop(plant::Plant& plant, LoopController& controller,
                          const SimOptions& options, std::ostream* csv);

}  // namespace hil::model
