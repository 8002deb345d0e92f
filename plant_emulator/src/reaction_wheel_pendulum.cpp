#include "hil/plant/reaction_wheel_pendulum.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hil::plant {
namespace {

constexpr std::array<std::string_view, ReactionWheelPendulum::kStateSize> kStateNames = {
    "theta_rad", "theta_dot_rad_s", "wheel_angle_rad", "wheel_speed_rad_s"};

// Validation runs before any member that could divide by a bad parameter is built.
const RwpParams& validated(const RwpParams& params) {
  validate_rwp_params(params);
  return params;
}

}  // namespace

ReactionWheelPendulum::ReactionWheelPendulum(const RwpParams& params)
    : params_(validated(params)),
      gravity_torque_scale_Nm_(params.total_mass_kg() * params.gravity_m_s2 *
                               params.com_distance_m),
      hbridge_(params.hbridge),
      pendulum_encoder_(params.pendulum_encoder),
      motor_encoder_(params.motor_encoder),
      x_(params.initial_state[0], params.initial_state[1], params.initial_state[2],
         params.initial_state[3]) {}

std::span<const std::string_view> ReactionWheelPendulum::state_names() const noexcept {
  return kStateNames;
}

void ReactionWheelPendulum::set_actuators(std::span<const double> duty) noexcept {
  if (!duty.empty()) hbridge_.set_duty(duty[0]);
}

double ReactionWheelPendulum::motor_speed_rad_s(double theta_dot,
                                                double wheel_speed) const noexcept {
  return params_.motor_speed_relative ? wheel_speed - theta_dot : wheel_speed;
}

double ReactionWheelPendulum::current_A(double voltage_V, bool open_circuit,
                                        double motor_speed) const noexcept {
  if (open_circuit) return 0.0;
  // Armature inductance is neglected (the paper gives none; L/R_a of small coreless motors is far
  // below the 5 ms control period).
  return (voltage_V - params_.gear_ratio * params_.back_emf_V_s * motor_speed) /
         params_.armature_resistance_ohm;
}

Eigen::Vector4d ReactionWheelPendulum::derivative(const Eigen::Vector4d& x, double voltage_V,
                                                  bool open_circuit) const noexcept {
  const double theta = x[kTheta];
  const double theta_dot = x[kThetaDot];
  const double wheel_speed = x[kWheelSpeed];
  const double motor_speed = motor_speed_rad_s(theta_dot, wheel_speed);
  const double current = current_A(voltage_V, open_circuit, motor_speed);
  // Torque the motor applies to the wheel; the body receives -tau (action = reaction), so it is
  // internal and cancels in the angular momentum about the pivot.
  const double tau = params_.gear_ratio * params_.torque_constant_Nm_A * current -
                     params_.motor_friction_Nms * motor_speed;
  const double theta_ddot =
      (gravity_torque_scale_Nm_ * std::sin(theta) - params_.pivot_friction_Nms * theta_dot - tau) /
      params_.pendulum_inertia_kgm2;
  const double wheel_accel = tau / params_.wheel_inertia_kgm2;
  return {theta_dot, theta_ddot, wheel_speed, wheel_accel};
}

void ReactionWheelPendulum::step(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const double v = hbridge_.voltage_V();
  const bool open = hbridge_.open_circuit();
  const Eigen::Vector4d k1 = derivative(x_, v, open);
  const Eigen::Vector4d k2 = derivative(x_ + (0.5 * dt_s) * k1, v, open);
  const Eigen::Vector4d k3 = derivative(x_ + (0.5 * dt_s) * k2, v, open);
  const Eigen::Vector4d k4 = derivative(x_ + dt_s * k3, v, open);
  x_ += (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

  const double increment = dt_s - time_compensation_s_;
  const double new_time = time_s_ + increment;
  time_compensation_s_ = (new_time - time_s_) - increment;
  time_s_ = new_time;
}

void ReactionWheelPendulum::read_sensors(std::span<int32_t> counts) const noexcept {
  if (counts.size() > kPendulumEncoder) {
    counts[kPendulumEncoder] = pendulum_encoder_.counts(x_[kTheta]);
  }
  if (counts.size() > kMotorEncoder) {
    const double motor_angle_rad = params_.gear_ratio * (x_[kWheelAngle] - x_[kTheta]);
    counts[kMotorEncoder] = motor_encoder_.counts(motor_angle_rad);
  }
}

double ReactionWheelPendulum::balance_angle_rad() const noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double theta = x_[kTheta];
  return theta - kTwoPi * std::floor((theta + std::numbers::pi) / kTwoPi);
}

void ReactionWheelPendulum::reset(std::span<const double> x0) {
  if (x0.size() != kStateSize) {
    throw std::invalid_argument("ReactionWheelPendulum::reset: state has " +
                                std::to_string(x0.size()) + " entries; allowed exactly 4 " +
                                "[theta_rad, theta_dot_rad_s, wheel_angle_rad, wheel_speed_rad_s]");
  }
  for (std::size_t i = 0; i < kStateSize; ++i) {
    if (!std::isfinite(x0[i])) {
      throw std::invalid_argument("ReactionWheelPendulum::reset: " + std::string(kStateNames[i]) +
                                  " is not finite; allowed any finite value");
    }
  }
  x_ = Eigen::Vector4d(x0[0], x0[1], x0[2], x0[3]);
  time_s_ = 0.0;
  time_compensation_s_ = 0.0;
  hbridge_.set_duty(0.0);
}

double ReactionWheelPendulum::total_energy_J() const noexcept {
  const double theta_dot = x_[kThetaDot];
  const double wheel_speed = x_[kWheelSpeed];
  return 0.5 * params_.pendulum_inertia_kgm2 * theta_dot * theta_dot +
         0.5 * params_.wheel_inertia_kgm2 * wheel_speed * wheel_speed +
         gravity_torque_scale_Nm_ * std::cos(x_[kTheta]);
}

double ReactionWheelPendulum::angular_momentum_Nms() const noexcept {
  return params_.pendulum_inertia_kgm2 * x_[kThetaDot] +
         params_.wheel_inertia_kgm2 * x_[kWheelSpeed];
}

double ReactionWheelPendulum::gravity_torque_Nm() const noexcept {
  return gravity_torque_scale_Nm_ * std::sin(x_[kTheta]);
}

double ReactionWheelPendulum::wheel_speed_relative_rad_s() const noexcept {
  return x_[kWheelSpeed] - x_[kThetaDot];
}

double ReactionWheelPendulum::motor_current_A() const noexcept {
  return current_A(hbridge_.voltage_V(), hbridge_.open_circuit(),
                   motor_speed_rad_s(x_[kThetaDot], x_[kWheelSpeed]));
}

double ReactionWheelPendulum::motor_torque_Nm() const noexcept {
  const double motor_speed = motor_speed_rad_s(x_[kThetaDot], x_[kWheelSpeed]);
  return params_.gear_ratio * params_.torque_constant_Nm_A * motor_current_A() -
         params_.motor_friction_Nms * motor_speed;
}

}  // namespace hil::plant
