#include "hil/model/closed_loop_sim.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "hil/link/frames.hpp"
#include "hil/plant/registry.hpp"

namespace hil::model {

SimResult run_closed_loop(plant::Plant& plant, fw::Controller& controller,
                          const SimOptions& options, std::ostream* csv) {
  const plant::JudgedFn judged =
      options.judged != nullptr ? options.judged : plant::entry_of(plant).judged.value;
  const double step_s = options.step_s > 0.0 ? options.step_s : plant.nominal_step_s();
  if (!(step_s > 0.0)) throw std::invalid_argument("sim: step = 0; allowed > 0 (--step)");
  if (!(options.duration_s > 0.0)) {
    throw std::invalid_argument("sim: duration = " + std::to_string(options.duration_s) +
                                "; allowed > 0 (--duration)");
  }
  const auto steps = static_cast<std::size_t>(std::llround(options.duration_s / step_s));
  // Controller updates on whole plant steps (the DUT's timer is a multiple of the plant rate).
  const auto steps_per_update = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::llround(controller.control_period_s() / step_s)));
  std::array<std::int32_t, 16> sensors{};
  std::array<double, link::kMaxChannels> duty{};
  const std::size_t duty_count = std::min(plant.actuator_count(), duty.size());
  const std::size_t sensor_count = std::min(plant.sensor_count(), sensors.size());
  const std::span<std::int32_t> sensor_span(sensors.data(), sensor_count);
  if (csv != nullptr) {
    *csv << "time_s";
    for (const auto n : plant.state_names()) *csv << ',' << n;
    const auto actuators = plant.actuator_ports();
    for (std::size_t i = 0; i < duty_count; ++i) *csv << ',' << actuators[i].name;
    const auto ports = plant.sensor_ports();
    for (std::size_t i = 0; i < sensor_count; ++i) *csv << ',' << ports[i].name;
    *csv << '\n';
    csv->precision(9);
  }
  SimResult result;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < steps; ++k) {
    if (k % steps_per_update == 0) {
      plant.read_sensors(sensor_span);
      controller.on_sensor(static_cast<std::uint32_t>(k / steps_per_update), sensor_span);
      const std::size_t n = controller.compute(std::span<double>(duty.data(), duty_count));
      plant.set_actuators(std::span<const double>(duty.data(), n));
    }
    plant.step(step_s);
    result.max_abs_balance_angle_rad =
        std::max(result.max_abs_balance_angle_rad, std::abs(judged(plant)));
    if (csv != nullptr && (k % std::max<std::size_t>(1, options.csv_decimation)) == 0) {
      *csv << plant.time_s();
      for (const double v : plant.state()) *csv << ',' << v;
      for (std::size_t i = 0; i < duty_count; ++i) *csv << ',' << duty[i];
      plant.read_sensors(sensor_span);
      for (const auto s : sensor_span) *csv << ',' << s;
      *csv << '\n';
    }
  }
  const auto stop = std::chrono::steady_clock::now();
  result.steps = steps;
  result.simulated_s = plant.time_s();
  result.wall_s = std::chrono::duration<double>(stop - start).count();
  result.sim_seconds_per_wall_second =
      result.wall_s > 0.0 ? result.simulated_s / result.wall_s : 0.0;
  result.final_balance_angle_rad = judged(plant);
  result.final_state.assign(plant.state().begin(), plant.state().end());
  return result;
}

}  // namespace hil::model
