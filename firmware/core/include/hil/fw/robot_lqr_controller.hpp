#pragma once
// The corrected controller for the two-wheeled robot (seed 002): discrete LQR state feedback
//   U = -(k_theta theta + k_psi psi + k_theta_dot theta_dot + k_psi_dot psi_dot)   [V]
// at the paper's 10 ms, the duty U / V_battery from the battery ADC, up to the full battery.
//   psi      the complementary filter of eq. 60 on the IMU registers (as the paper's controller)
//   psi_dot  the gyro rate directly: no differentiation, so no controller pole at z = -1
//   theta    the wheel encoders (wheel relative to the body, theta + psi) minus psi
//   theta_dot  theta differenced over one period
// Why it replaces the paper's PID (docs/models.md "Why the motor-2 robot falls"): the Tustin
// derivative puts the sampled loop's pole at z = -1.13, and the 6 V the paper allows cannot catch
// 5 deg on the paper's motor-2 model whatever the controller (the recoverable lean is
// k U_max / lambda = 4.9 deg at 6 V, 6.8 deg at 8.4 V).
// Portable: no heap, no exceptions.
#include <array>
#include <cstddef>
#include <cstdint>

#include "hil/fw/complementary_filter.hpp"
#include "hil/fw/controller.hpp"

namespace hil::fw {

struct RobotLqrControllerConfig {
  ComplementaryFilterConfig filter;  // filter.dt_s is set to sample_time_s
  double sample_time_s = 0.01;
  // Gains in V per rad and V per rad/s over (theta, psi, theta_dot, psi_dot): 8.4 V times
  //   hil-model lqr --plant two_wheeled_robot --plant-config
  //     config/plants/two_wheeled_robot_motor2.toml --ts 0.01 --q 1,100,0.1,0.1 --r 1
  //     --states theta_rad,psi_rad,theta_dot_rad_s,psi_dot_rad_s --same-duty
  // (K per duty at the full 8.4 V battery).
  std::array<double, 4> gains_V = {-4.77573, 200.471, -4.72432, 19.1208};
  double max_voltage_V = 8.4;  // the full battery: the motors' 6 V nominal is exceeded briefly
  double wheel_rad_per_count = 0.0174532925199432958;  // the encoder port's scale
  int32_t battery_adc_max_code = 1023;
  double battery_V_at_full = 10.0;
  std::size_t left_wheel_port = 0, right_wheel_port = 1;
  std::size_t accel_x_port = 2, accel_z_port = 4, gyro_y_port = 6, battery_port = 8;

  // The MCU build's generated configuration is checked against the registry's with it.
  bool operator==(const RobotLqrControllerConfig&) const = default;
};

class RobotLqrController final : public SingleDutyController {
 public:
  // The left and right motor take the same duty (the robot is balanced, not steered).
  static constexpr std::size_t kMotorChannels = 2;
  explicit RobotLqrController(const RobotLqrControllerConfig& config) noexcept;

  std::string_view name() const noexcept override { return "RobotLqrController"; }
  double control_period_s() const noexcept override { return cfg_.sample_time_s; }
  // Ignores a frame without the battery port (a link that truncates the channels).
  void on_sensor(uint32_t seq, std::span<const int32_t> codes) noexcept override;
  double update() noexcept override;
  void reset() noexcept override;
  // The state estimate the last update() acted on: theta, psi, theta_dot, psi_dot.
  const std::array<double, 4>& state_estimate() const noexcept { return x_; }
  double tilt_rad() const noexcept override { return x_[1]; }  // psi
  double voltage_command_V() const noexcept { return voltage_V_; }

  // What it was built with (the MCU build generates its configuration from it).
  const RobotLqrControllerConfig& config() const noexcept { return cfg_; }

 private:
  RobotLqrControllerConfig cfg_;
  ComplementaryFilter filter_;
  int16_t ax_ = 0, az_ = 0, gy_ = 0;
  double wheel_counts_mean_ = 0;  // of left and right
  int32_t battery_code_ = 0;
  bool has_theta_ = false;  // theta_dot needs one earlier theta
  std::array<double, 4> x_{};
  double voltage_V_ = 0;
};

}  // namespace hil::fw
