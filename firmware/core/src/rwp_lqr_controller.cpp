#include "hil/fw/rwp_lqr_controller.hpp"

#include <cmath>

namespace hil::fw {
namespace {
constexpr double kTwoPi = 6.283185307179586;
}

RwpLqrController::RwpLqrController(const RwpControllerConfig& config) noexcept
    : cfg_(config),
      alpha_(std::exp(-kTwoPi * config.velocity_filter_hz * config.control_period_s)) {}

void RwpLqrController::reset() noexcept {
  has_sensor_ = false;
  has_previous_ = false;
  est_ = {};
  wheel_rel_rad_s_ = 0;
}

void RwpLqrController::on_sensor(uint32_t sensor_seq, int32_t pendulum_counts,
                                 int32_t motor_counts) noexcept {
  seq_ = sensor_seq;
  pend_ = pendulum_counts;
  motor_ = motor_counts;
  has_sensor_ = true;
}

double RwpLqrController::update() noexcept {
  if (!has_sensor_) return 0.0;
  const double pend_quantum_rad = kTwoPi / cfg_.pendulum_counts_per_rev;
  const double wheel_quantum_rad = kTwoPi / (cfg_.motor_counts_per_rev * cfg_.gear_ratio);
  // Wrap the angle into (-pi, pi] so that a pendulum that fell over and came round is handled.
  const int32_t half_rev = cfg_.pendulum_counts_per_rev / 2;
  int32_t within = pend_ % cfg_.pendulum_counts_per_rev;
  if (within > half_rev) within -= cfg_.pendulum_counts_per_rev;
  if (within <= -half_rev) within += cfg_.pendulum_counts_per_rev;
  est_.theta_rad = within * pend_quantum_rad;

  if (has_previous_) {
    const double raw_theta_dot =
        count_delta(pend_, prev_pend_) * pend_quantum_rad / cfg_.control_period_s;
    const double raw_wheel_rel =
        count_delta(motor_, prev_motor_) * wheel_quantum_rad / cfg_.control_period_s;
    est_.theta_dot_rad_s = alpha_ * est_.theta_dot_rad_s + (1.0 - alpha_) * raw_theta_dot;
    wheel_rel_rad_s_ = alpha_ * wheel_rel_rad_s_ + (1.0 - alpha_) * raw_wheel_rel;
  }
  est_.wheel_speed_rad_s =
      cfg_.wheel_speed_absolute ? wheel_rel_rad_s_ + est_.theta_dot_rad_s : wheel_rel_rad_s_;
  prev_pend_ = pend_;
  prev_motor_ = motor_;
  has_previous_ = true;

  const auto& K = cfg_.gain_K;
  double u = -(K[0] * est_.theta_rad + K[1] * est_.theta_dot_rad_s + K[2] * est_.wheel_speed_rad_s);
  if (u > cfg_.max_duty) u = cfg_.max_duty;
  if (u < -cfg_.max_duty) u = -cfg_.max_duty;
  return u;
}

}  // namespace hil::fw
