#include "hil/fw/cart_pendulum_controller.hpp"

#include <cmath>

namespace hil::fw {
namespace {
constexpr double kTwoPi = 6.283185307179586;
}

CartPendulumController::CartPendulumController(const CartPendulumControllerConfig& config) noexcept
    : cfg_(config),
      alpha_(std::exp(-kTwoPi * config.velocity_filter_hz * config.control_period_s)) {}

void CartPendulumController::reset() noexcept {
  has_sensor_ = false;
  has_previous_ = false;
  est_ = {};
}

void CartPendulumController::on_sensor(int32_t position_code, int32_t angle_code) noexcept {
  position_code_ = position_code;
  angle_code_ = angle_code;
  has_sensor_ = true;
}

double CartPendulumController::update() noexcept {
  if (!has_sensor_) return 0.0;
  const double full = static_cast<double>(cfg_.adc_max_code);
  est_.x_m = cfg_.position_at_zero_m +
             position_code_ * (cfg_.position_at_full_m - cfg_.position_at_zero_m) / full;
  est_.theta_rad = cfg_.angle_at_zero_rad +
                   angle_code_ * (cfg_.angle_at_full_rad - cfg_.angle_at_zero_rad) / full;
  if (has_previous_) {
    const double raw_x_dot = (est_.x_m - prev_x_) / cfg_.control_period_s;
    const double raw_theta_dot = (est_.theta_rad - prev_theta_) / cfg_.control_period_s;
    est_.x_dot_m_s = alpha_ * est_.x_dot_m_s + (1.0 - alpha_) * raw_x_dot;
    est_.theta_dot_rad_s = alpha_ * est_.theta_dot_rad_s + (1.0 - alpha_) * raw_theta_dot;
  }
  prev_x_ = est_.x_m;
  prev_theta_ = est_.theta_rad;
  has_previous_ = true;
  const auto& K = cfg_.gain_K;
  double u = -(K[0] * est_.x_m + K[1] * est_.x_dot_m_s + K[2] * est_.theta_rad +
               K[3] * est_.theta_dot_rad_s);
  if (u > cfg_.max_output) u = cfg_.max_output;
  if (u < -cfg_.max_output) u = -cfg_.max_output;
  return u;
}

}  // namespace hil::fw
