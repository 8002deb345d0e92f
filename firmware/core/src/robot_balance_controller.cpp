#include "hil/fw/robot_balance_controller.hpp"

#include <algorithm>

namespace hil::fw {

RobotBalanceController::RobotBalanceController(const RobotBalanceControllerConfig& config) noexcept
    : SingleDutyController(kMotorChannels),
      cfg_(config),
      filter_(config.filter),
      pid_(config.pid) {}

void RobotBalanceController::reset() noexcept {
  filter_.reset();
  pid_.reset();
  has_sensor_ = false;
  voltage_V_ = 0;
}

void RobotBalanceController::on_sensor(int16_t accel_x, int16_t accel_z, int16_t gyro_y,
                                       int32_t battery_code) noexcept {
  ax_ = accel_x;
  az_ = accel_z;
  gy_ = gyro_y;
  battery_code_ = battery_code;
  has_sensor_ = true;
}

void RobotBalanceController::on_sensor(uint32_t seq, std::span<const int32_t> codes) noexcept {
  const std::size_t needed =
      1 + std::max({cfg_.accel_x_port, cfg_.accel_z_port, cfg_.gyro_y_port, cfg_.battery_port});
  if (codes.size() < needed) return;
  seq_ = seq;
  // The IMU ports carry int16 registers sign-extended to int32.
  on_sensor(static_cast<int16_t>(codes[cfg_.accel_x_port]),
            static_cast<int16_t>(codes[cfg_.accel_z_port]),
            static_cast<int16_t>(codes[cfg_.gyro_y_port]), codes[cfg_.battery_port]);
}

double RobotBalanceController::update() noexcept {
  if (!has_sensor_) return 0.0;
  const double psi = filter_.update(ax_, az_, gy_);
  // Negative feedback on psi (reference 0): e = 0 - psi.
  double u = pid_.update(-psi);
  if (u > cfg_.max_voltage_V) u = cfg_.max_voltage_V;
  if (u < -cfg_.max_voltage_V) u = -cfg_.max_voltage_V;
  voltage_V_ = u;
  const double battery_V =
      battery_code_ * cfg_.battery_V_at_full / static_cast<double>(cfg_.battery_adc_max_code);
  if (!(battery_V > 0.5)) return 0.0;  // no battery reading: do not drive
  double duty = u / battery_V;
  if (duty > 1.0) duty = 1.0;
  if (duty < -1.0) duty = -1.0;
  return duty;
}

}  // namespace hil::fw
