#include "hil/fw/rwp_swing_up_controller.hpp"

#include <cmath>

namespace hil::fw {
namespace {

constexpr double kPi = 3.141592653589793;

// To [-pi, pi).
double wrapped(double a) noexcept {
  return a - 2.0 * kPi * std::floor((a + kPi) / (2.0 * kPi));
}

}  // namespace

void RwpSwingUpController::on_sensor(uint32_t seq, std::span<const int32_t> codes) noexcept {
  lqr_.on_sensor(seq, codes);  // ignores a frame without both encoders
  has_sensor_ = lqr_.has_sensor();
  if (codes.size() >= 2) seq_ = seq;
}

void RwpSwingUpController::reset() noexcept {
  lqr_.reset();
  has_sensor_ = false;
  balancing_ = false;
  energy_J_ = 0;
}

double RwpSwingUpController::tilt_rad() const noexcept {
  return std::nan("");
}

double RwpSwingUpController::update() noexcept {
  if (!has_sensor_) return 0.0;
  // Every period, so that the estimator's filtered rates are warm when the LQR takes over.
  const double lqr_duty = lqr_.update();
  const RwpEstimate& e = lqr_.estimate();  // theta wrapped, 0 upright
  const double mgd = cfg_.gravity_torque_Nm;
  energy_J_ = 0.5 * cfg_.pendulum_inertia_kgm2 * e.theta_dot_rad_s * e.theta_dot_rad_s +
              mgd * (std::cos(e.theta_rad) - 1.0);
  const double off_upright = std::abs(e.theta_rad);
  if (!balancing_ && off_upright < cfg_.catch_angle_rad) balancing_ = true;
  if (balancing_ && off_upright > cfg_.release_angle_rad) balancing_ = false;
  if (balancing_) return lqr_duty;
  double drive = cfg_.pump_gain * (0.0 - energy_J_) / (2.0 * mgd);
  if (drive > 1.0) drive = 1.0;
  if (drive < 0.0) drive = 0.0;
  const double phi = wrapped(e.theta_rad - kPi);  // 0 at the bottom
  const double duty = (phi > 0.0 ? -1.0 : 1.0) * drive;
  const double max_duty = cfg_.lqr.max_duty;
  return duty > max_duty ? max_duty : (duty < -max_duty ? -max_duty : duty);
}

}  // namespace hil::fw
