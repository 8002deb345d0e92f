#pragma once
// Offline closed-loop simulation, faster than real time: a plant stepped at its nominal rate with
// its reference controller of firmware/core in the loop (sampling the plant's sensors and updating
// at its own control period, its output held in between), CSV out. The controller comes from the
// plant registry (plant::make_reference_controller).
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "hil/fw/controller.hpp"
#include "hil/plant/plant.hpp"

namespace hil::model {

struct SimOptions {
  double duration_s = 5.0;
  double step_s = 0.0;              // 0 = the plant's nominal step
  std::size_t csv_decimation = 10;  // one CSV row every this many plant steps
  // What max/final_balance_angle_rad measure; nullptr = the plant's registry entry's judged
  // quantity (angle from upright, robot pitch).
  plant::JudgedFn judged = nullptr;
};

struct SimResult {
  std::size_t steps = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double sim_seconds_per_wall_second = 0.0;
  // The judged quantity (SimOptions::judged), in its unit (rad for the three plants).
  double max_abs_balance_angle_rad = 0.0;
  double final_balance_angle_rad = 0.0;
  std::vector<double> final_state;
};

// Runs the loop; writes "time_s,<state names>,<actuator port names>,<sensor port names>" rows to
// csv if non-null. Throws std::invalid_argument for a bad step or duration.
SimResult run_closed_loop(plant::Plant& plant, fw::Controller& controller,
                          const SimOptions& options, std::ostream* csv);

}  // namespace hil::model
