#pragma once
// Reference controller for the two-wheeled robot (seed 002): complementary filter (eq. 60) on the
// raw IMU registers, the paper's Tustin PID (eq. 68, 71) on psi with reference 0, output a motor
// voltage U clamped to the motors' nominal voltage, then the PWM duty U / V_battery from the
// battery ADC ("the PWM is adjusted to the voltage read by the A/D converter").
// Portable: no heap, no exceptions.
#include <cstddef>
#include <cstdint>

#include "hil/fw/complementary_filter.hpp"
#include "hil/fw/controller.hpp"
#include "hil/fw/tustin_pid.hpp"

namespace hil::fw {

struct RobotBalanceControllerConfig {
  ComplementaryFilterConfig filter;
  TustinPidConfig pid;
  double max_voltage_V = 6.0;           // V_n of the motor (Table 3)
  int32_t battery_adc_max_code = 1023;  // 10-bit PIC ADC
  double battery_V_at_full = 10.0;      // divider calibration
  // Sensor ports read (the robot's port table: accel_x, accel_z, gyro_y, battery_voltage).
  std::size_t accel_x_port = 2, accel_z_port = 4, gyro_y_port = 6, battery_port = 8;

  // The MCU build's generated configuration is checked against the registry's with it.
  bool operator==(const RobotBalanceControllerConfig&) const = default;
};

// One duty (both motors).
class RobotBalanceController final : public SingleDutyController {
 public:
  // The left and right motor take the same duty (the robot is balanced, not steered).
  static constexpr std::size_t kMotorChannels = 2;
  explicit RobotBalanceController(const RobotBalanceControllerConfig& config) noexcept;
  void on_sensor(int16_t accel_x, int16_t accel_z, int16_t gyro_y, int32_t battery_code) noexcept;

  // Controller
  std::string_view name() const noexcept override { return "RobotBalanceController"; }
  double control_period_s() const noexcept override { return cfg_.pid.sample_time_s; }
  // Ignores a frame without the battery port (a link that truncates the channels).
  void on_sensor(uint32_t seq, std::span<const int32_t> codes) noexcept override;
  // One control period (= filter dt = PID T): returns the duty in [-1, 1].
  double update() noexcept override;
  double angle_rad() const noexcept { return filter_.angle_rad(); }
  double tilt_rad() const noexcept override { return filter_.angle_rad(); }
  double voltage_command_V() const noexcept { return voltage_V_; }
  void reset() noexcept override;

  // What it was built with (the MCU build generates its configuration from it).
  const RobotBalanceControllerConfig& config() const noexcept { return cfg_; }

 private:
  RobotBalanceControllerConfig cfg_;
  ComplementaryFilter filter_;
  TustinPid pid_;
  int16_t ax_ = 0, az_ = 0, gy_ = 0;
  int32_t battery_code_ = 0;
  double voltage_V_ = 0;
};

}  // namespace hil::fw
