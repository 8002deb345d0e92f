#include "hil/fw/robot_lqr_controller.hpp"

#include <algorithm>

namespace hil::fw {
namespace {

ComplementaryFilterConfig filter_at(ComplementaryFilterConfig c, double dt_s) noexcept {
  c.dt_s = dt_s;
  return c;
}

}  // namespace

RobotLqrController::RobotLqrController(const RobotLqrControllerConfig& config) noexcept
    : SingleDutyController(kMotorChannels),
      cfg_(config),
      filter_(filter_at(config.filter, config.sample_time_s)) {}

void RobotLqrController::reset() noexcept {
  filter_.reset();
  has_sensor_ = false;
  has_theta_ = false;
  x_ = {};
  voltage_V_ = 0;
}

void RobotLqrController::on_sensor(uint32_t seq, std::span<const int32_t> codes) noexcept {
  const std::size_t needed =
      1 + std::max({cfg_.left_wheel_port, cfg_.right_wheel_port, cfg_.accel_x_port,
                    cfg_.accel_z_port, cfg_.gyro_y_port, cfg_.battery_port});
  if (codes.size() < needed) return;
  seq_ = seq;
  // The IMU ports carry int16 registers sign-extended to int32.
  ax_ = static_cast<int16_t>(codes[cfg_.accel_x_port]);
  az_ = static_cast<int16_t>(codes[cfg_.accel_z_port]);
  gy_ = static_cast<int16_t>(codes[cfg_.gyro_y_port]);
  wheel_counts_mean_ = 0.5 * (static_cast<double>(codes[cfg_.left_wheel_port]) +
                              static_cast<double>(codes[cfg_.right_wheel_port]));
  battery_code_ = codes[cfg_.battery_port];
  has_sensor_ = true;
}

double RobotLqrController::update() noexcept {
  if (!has_sensor_) return 0.0;
  const double psi = filter_.update(ax_, az_, gy_);
  // The encoders measure the wheel relative to the body: theta + psi (docs/protocol.md).
  const double wheel_rel_rad = wheel_counts_mean_ * cfg_.wheel_rad_per_count;
  const double theta = wheel_rel_rad - psi;
  const double theta_dot = has_theta_ ? (theta - x_[0]) / cfg_.sample_time_s : 0.0;
  has_theta_ = true;
  x_ = {theta, psi, theta_dot, filter_.rate_rad_s()};
  double u = 0.0;
  for (std::size_t i = 0; i < x_.size(); ++i) u -= cfg_.gains_V[i] * x_[i];
  voltage_V_ = std::clamp(u, -cfg_.max_voltage_V, cfg_.max_voltage_V);
  const double battery_V =
      battery_code_ * cfg_.battery_V_at_full / static_cast<double>(cfg_.battery_adc_max_code);
  if (!(battery_V > 0.5)) return 0.0;  // no battery reading: do not drive
  return std::clamp(voltage_V_ / battery_V, -1.0, 1.0);
}

}  // namespace hil::fw
