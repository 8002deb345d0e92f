#include "hil/model/closed_loop_sim.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "hil/fw/cart_pendulum_controller.hpp"
#include "hil/fw/robot_balance_controller.hpp"
#include "hil/fw/rwp_lqr_controller.hpp"
#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/two_wheeled_robot.hpp"

namespace hil::model {
namespace {

class RwpAdapter final : public LoopController {
 public:
  RwpAdapter(const plant::ReactionWheelPendulum& p, double period_s)
      : controller_(config(p, period_s)), period_s_(config(p, period_s).control_period_s) {}
  std::string_view name() const noexcept override { return "RwpLqrController"; }
  double control_period_s() const noexcept override { return period_s_; }
  void on_sensors(std::span<const std::int32_t> s) noexcept override {
    controller_.on_sensor(seq_++, s[0], s[1]);
  }
  double update() noexcept override { return controller_.update(); }

 private:
  static fw::RwpControllerConfig config(const plant::ReactionWheelPendulum& p, double period_s) {
    fw::RwpControllerConfig c;
    c.pendulum_counts_per_rev = p.pendulum_encoder().decoded_counts_per_rev();
    c.motor_counts_per_rev = p.motor_encoder().decoded_counts_per_rev();
    c.gear_ratio = p.params().gear_ratio;
    if (period_s > 0.0) c.control_period_s = period_s;
    return c;
  }
  fw::RwpLqrController controller_;
  double period_s_;
  std::uint32_t seq_ = 0;
};

class CartAdapter final : public LoopController {
 public:
  CartAdapter(const plant::CartPendulum& p, double period_s) : controller_(config(p, period_s)) {
    period_s_ = config(p, period_s).control_period_s;
  }
  std::string_view name() const noexcept override { return "CartPendulumController"; }
  double control_period_s() const noexcept override { return period_s_; }
  void on_sensors(std::span<const std::int32_t> s) noexcept override {
    controller_.on_sensor(s[0], s[1]);
  }
  double update() noexcept override { return controller_.update(); }

 private:
  static fw::CartPendulumControllerConfig config(const plant::CartPendulum& p, double period_s) {
    fw::CartPendulumControllerConfig c;
    c.adc_max_code = p.position_adc().max_code();
    c.position_at_zero_m = p.params().position_adc.value_at_zero;
    c.position_at_full_m = p.params().position_adc.value_at_full;
    c.angle_at_zero_rad = p.params().angle_adc.value_at_zero;
    c.angle_at_full_rad = p.params().angle_adc.value_at_full;
    if (period_s > 0.0) c.control_period_s = period_s;
    return c;
  }
  fw::CartPendulumController controller_;
  double period_s_ = 0.0;
};

class RobotAdapter final : public LoopController {
 public:
  RobotAdapter(const plant::TwoWheeledRobot& p, double period_s)
      : controller_(config(p, period_s)) {
    period_s_ = config(p, period_s).pid.sample_time_s;
  }
  std::string_view name() const noexcept override { return "RobotBalanceController"; }
  double control_period_s() const noexcept override { return period_s_; }
  void on_sensors(std::span<const std::int32_t> s) noexcept override {
    using R = plant::TwoWheeledRobot;
    controller_.on_sensor(static_cast<std::int16_t>(s[R::kAccelX]),
                          static_cast<std::int16_t>(s[R::kAccelZ]),
                          static_cast<std::int16_t>(s[R::kGyroY]), s[R::kBatteryAdc]);
  }
  double update() noexcept override { return controller_.update(); }

 private:
  static fw::RobotBalanceControllerConfig config(const plant::TwoWheeledRobot& p, double period_s) {
    fw::RobotBalanceControllerConfig c;
    c.filter.gyro_lsb_per_dps = p.imu().gyro_lsb_per_rad_s() * (3.141592653589793 / 180.0);
    if (period_s > 0.0) {
      c.filter.dt_s = period_s;
      c.pid.sample_time_s = period_s;
    }
    c.battery_adc_max_code = p.battery_adc().max_code();
    c.battery_V_at_full = p.params().battery_adc.value_at_full;
    return c;
  }
  fw::RobotBalanceController controller_;
  double period_s_ = 0.0;
};

}  // namespace

std::unique_ptr<LoopController> make_reference_controller(const plant::Plant& plant,
                                                          double control_period_s) {
  if (const auto* rwp = dynamic_cast<const plant::ReactionWheelPendulum*>(&plant)) {
    return std::make_unique<RwpAdapter>(*rwp, control_period_s);
  }
  if (const auto* cart = dynamic_cast<const plant::CartPendulum*>(&plant)) {
    return std::make_unique<CartAdapter>(*cart, control_period_s);
  }
  if (const auto* robot = dynamic_cast<const plant::TwoWheeledRobot*>(&plant)) {
    return std::make_unique<RobotAdapter>(*robot, control_period_s);
  }
  throw std::invalid_argument("sim: no reference controller for plant \"" +
                              std::string(plant.name()) + "\"");
}

SimResult run_closed_loop(plant::Plant& plant, LoopController& controller,
                          const SimOptions& options, std::ostream* csv) {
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
  const std::size_t sensor_count = std::min(plant.sensor_count(), sensors.size());
  const std::span<std::int32_t> sensor_span(sensors.data(), sensor_count);
  if (csv != nullptr) {
    *csv << "time_s";
    for (const auto n : plant.state_names()) *csv << ',' << n;
    *csv << ",duty";
    const auto names = plant.sensor_names();
    for (std::size_t i = 0; i < sensor_count; ++i) {
      *csv << ',' << (i < names.size() ? std::string(names[i]) : "sensor" + std::to_string(i));
    }
    *csv << '\n';
    csv->precision(9);
  }
  SimResult result;
  double duty = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < steps; ++k) {
    if (k % steps_per_update == 0) {
      plant.read_sensors(sensor_span);
      controller.on_sensors(sensor_span);
      duty = controller.update();
      plant.set_actuators(std::span<const double>(&duty, 1));
    }
    plant.step(step_s);
    result.max_abs_balance_angle_rad =
        std::max(result.max_abs_balance_angle_rad, std::abs(plant.balance_angle_rad()));
    if (csv != nullptr && (k % std::max<std::size_t>(1, options.csv_decimation)) == 0) {
      *csv << plant.time_s();
      for (const double v : plant.state()) *csv << ',' << v;
      *csv << ',' << duty;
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
  result.final_balance_angle_rad = plant.balance_angle_rad();
  result.final_state.assign(plant.state().begin(), plant.state().end());
  return result;
}

}  // namespace hil::model
