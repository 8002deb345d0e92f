#include "hil/plant/reaction_wheel_pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hil::plant {
namespace {

constexpr std::array<std::string_view, ReactionWheelPendulum::kBacklashStateSize> kStateNames = {
    "theta_rad",         "theta_dot_rad_s",      "wheel_angle_rad",
    "wheel_speed_rad_s", "motor_side_angle_rad", "motor_side_speed_rad_s"};

// Validation runs before any member that could divide by a bad parameter is built.
const RwpParams& validated(const RwpParams& params) {
  validate_rwp_params(params);
  return params;
}

DcMotorParams motor_params(const RwpParams& p) {
  DcMotorParams m;
  m.resistance_ohm = p.armature_resistance_ohm;
  m.torque_constant_Nm_A = p.torque_constant_Nm_A;
  m.back_emf_V_s = p.back_emf_V_s;
  m.gear_ratio = p.gear_ratio;
  m.viscous_friction_Nms = p.motor_friction_Nms;
  return m;
}

}  // namespace

ReactionWheelPendulum::ReactionWheelPendulum(const RwpParams& params)
    : params_(validated(params)),
      gravity_torque_scale_Nm_(params.total_mass_kg() * params.gravity_m_s2 *
                               params.com_distance_m),
      motor_(motor_params(params)),
      backlash_(params.backlash.dead_band_rad > 0.0),
      state_size_(backlash_ ? kBacklashStateSize : kStateSize),
      hbridge_(params.hbridge),
      pendulum_encoder_(params.pendulum_encoder),
      motor_encoder_(params.motor_encoder),
      contact_omega_rad_s_(backlash_ ? std::sqrt(params.backlash.contact_stiffness_Nm_rad *
                                                 (1.0 / params.motor_side_inertia_kgm2 +
                                                  1.0 / params.wheel_inertia_kgm2))
                                     : 0.0),
      ports_(rwp_ports(params)) {
  x_.setZero();
  for (std::size_t i = 0; i < kStateSize; ++i)
    x_[static_cast<Eigen::Index>(i)] = params.initial_state[i];
  // Gearbox output starts engaged with the wheel, at the centre of the play.
  x_[kMotorSideAngle] = x_[kWheelAngle] - x_[kTheta];
  x_[kMotorSideSpeed] = x_[kWheelSpeed] - x_[kThetaDot];
}

std::span<const std::string_view> ReactionWheelPendulum::state_names() const noexcept {
  return {kStateNames.data(), state_size_};
}

void ReactionWheelPendulum::set_actuators(std::span<const double> duty) noexcept {
  if (!duty.empty()) hbridge_.set_duty(duty[0]);
}

inline double ReactionWheelPendulum::motor_speed_rad_s(double theta_dot,
                                                       double wheel_speed) const noexcept {
  return params_.motor_speed_relative ? wheel_speed - theta_dot : wheel_speed;
}

inline double ReactionWheelPendulum::current_A(double voltage_V, bool open_circuit,
                                               double motor_speed) const noexcept {
  // Armature inductance is neglected (the paper gives none; L/R_a of small coreless motors is far
  // below the 5 ms control period).
  return motor_.current_A(voltage_V, motor_speed, open_circuit);
}

inline Eigen::Vector4d ReactionWheelPendulum::rigid_derivative(const Eigen::Vector4d& x,
                                                               double voltage_V,
                                                               bool open_circuit) const noexcept {
  const double theta = x[kTheta];
  const double theta_dot = x[kThetaDot];
  const double wheel_speed = x[kWheelSpeed];
  const double motor_speed = motor_speed_rad_s(theta_dot, wheel_speed);
  const double current = current_A(voltage_V, open_circuit, motor_speed);
  // Torque the motor applies to the wheel; the body receives -tau (action = reaction), so it is
  // internal and cancels in the angular momentum about the pivot.
  const double tau = motor_.output_torque_Nm(current, motor_speed);
  const double theta_ddot =
      (gravity_torque_scale_Nm_ * std::sin(theta) - params_.pivot_friction_Nms * theta_dot - tau) /
      params_.pendulum_inertia_kgm2;
  const double wheel_accel = tau / params_.wheel_inertia_kgm2;
  return {theta_dot, theta_ddot, wheel_speed, wheel_accel};
}

Eigen::Vector4d ReactionWheelPendulum::derivative(const Eigen::Vector4d& x, double voltage_V,
                                                  bool open_circuit) const noexcept {
  return rigid_derivative(x, voltage_V, open_circuit);
}

ReactionWheelPendulum::BacklashState ReactionWheelPendulum::derivative_with_backlash(
    const BacklashState& x, double voltage_V, bool open_circuit) const noexcept {
  const double theta = x[kTheta];
  const double theta_dot = x[kThetaDot];
  const double wheel_speed = x[kWheelSpeed];
  const double side_speed = x[kMotorSideSpeed];  // relative to the body
  // The paper's simplification takes the motor speed as absolute: w_s + theta_dot.
  const double motor_speed = params_.motor_speed_relative ? side_speed : side_speed + theta_dot;
  const double current = current_A(voltage_V, open_circuit, motor_speed);
  const double tau_motor = motor_.output_torque_Nm(current, motor_speed);
  const double deflection = x[kMotorSideAngle] - (x[kWheelAngle] - theta);
  const double deflection_rate = side_speed - (wheel_speed - theta_dot);
  const double tau_contact = backlash_torque_Nm(params_.backlash, deflection, deflection_rate);
  const double theta_ddot = (gravity_torque_scale_Nm_ * std::sin(theta) -
                             params_.pivot_friction_Nms * theta_dot - tau_motor) /
                            params_.pendulum_inertia_kgm2;
  BacklashState dx;
  dx << theta_dot, theta_ddot, wheel_speed, tau_contact / params_.wheel_inertia_kgm2, side_speed,
      (tau_motor - tau_contact) / params_.motor_side_inertia_kgm2 - theta_ddot;
  return dx;
}

bool ReactionWheelPendulum::evaluate_derivative(std::span<const double> x,
                                                std::span<const double> duty,
                                                std::span<double> dx) const noexcept {
  if (x.size() != state_size_ || dx.size() != state_size_ || duty.size() != 1) return false;
  const double effective = hbridge_.effective_duty_for(duty[0]);
  const double voltage = hbridge_.supply_V() * effective;
  const bool open =
      params_.hbridge.zero_mode == HBridgeParams::ZeroDutyMode::kCoast && effective == 0.0;
  if (backlash_) {
    BacklashState xs;
    for (std::size_t i = 0; i < kBacklashStateSize; ++i) xs[static_cast<Eigen::Index>(i)] = x[i];
    const BacklashState d = derivative_with_backlash(xs, voltage, open);
    for (std::size_t i = 0; i < kBacklashStateSize; ++i) dx[i] = d[static_cast<Eigen::Index>(i)];
  } else {
    const Eigen::Vector4d d = derivative(Eigen::Vector4d(x[0], x[1], x[2], x[3]), voltage, open);
    for (std::size_t i = 0; i < kStateSize; ++i) dx[i] = d[static_cast<Eigen::Index>(i)];
  }
  return true;
}

ReactionWheelPendulum::BacklashState ReactionWheelPendulum::rk4_with_backlash(
    const BacklashState& x, double dt_s, double voltage_V, bool open_circuit) const noexcept {
  const BacklashState k1 = derivative_with_backlash(x, voltage_V, open_circuit);
  const BacklashState k2 = derivative_with_backlash(x + (0.5 * dt_s) * k1, voltage_V, open_circuit);
  const BacklashState k3 = derivative_with_backlash(x + (0.5 * dt_s) * k2, voltage_V, open_circuit);
  const BacklashState k4 = derivative_with_backlash(x + dt_s * k3, voltage_V, open_circuit);
  return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

int ReactionWheelPendulum::contact_side(const BacklashState& x) const noexcept {
  const double deflection = x[kMotorSideAngle] - (x[kWheelAngle] - x[kTheta]);
  const double half = 0.5 * params_.backlash.dead_band_rad;
  return deflection > half ? 1 : (deflection < -half ? -1 : 0);
}

void ReactionWheelPendulum::step_with_backlash(double dt_s, double voltage_V,
                                               bool open_circuit) noexcept {
  // The contact torque has a kink where the teeth meet or part; RK4 across it would lose two
  // orders. Each step is split at those instants (regula falsi on the RK4 step itself), so that
  // every piece is smooth.
  constexpr int kMaxSplits = 8;
  const double half = 0.5 * params_.backlash.dead_band_rad;
  double remaining = dt_s;
  for (int split = 0; remaining > 0.0; ++split) {
    const int side0 = contact_side(x_);
    const BacklashState end = rk4_with_backlash(x_, remaining, voltage_V, open_circuit);
    if (contact_side(end) == side0 || split == kMaxSplits) {
      x_ = end;
      return;
    }
    // g < 0 before the event, > 0 after: leaving a contact (side0 != 0) or entering one.
    const auto g = [&](const BacklashState& x) {
      const double deflection = x[kMotorSideAngle] - (x[kWheelAngle] - x[kTheta]);
      return side0 != 0 ? half - side0 * deflection : std::abs(deflection) - half;
    };
    double lo = 0.0, hi = remaining, g_lo = g(x_), g_hi = g(end);
    int kept = 0;
    for (int it = 0; it < 60 && hi - lo > 1e-15 * dt_s && g_lo < 0.0; ++it) {
      const double t = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
      const double gt = g(rk4_with_backlash(x_, t, voltage_V, open_circuit));
      if (gt > 0.0) {
        hi = t;
        g_hi = gt;
        if (kept == -1) g_lo *= 0.5;
        kept = -1;
      } else {
        lo = t;
        g_lo = gt;
        if (kept == 1) g_hi *= 0.5;
        kept = 1;
      }
    }
    // hi is just past the event: the next piece starts in the new contact state.
    x_ = rk4_with_backlash(x_, hi, voltage_V, open_circuit);
    remaining -= hi;
  }
}

void ReactionWheelPendulum::step(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const double v = hbridge_.voltage_V();
  const bool open = hbridge_.open_circuit();
  if (backlash_) {
    // The contact is a stiff spring (frequency contact_omega_): RK4 loses energy as
    // (h omega)^6 per step, so the step is divided until h omega <= 0.015 (1e-7 of the energy over
    // 10 s of continuous rattling).
    const double substeps = std::max(1.0, std::ceil(dt_s * contact_omega_rad_s_ / 0.015));
    const double h = dt_s / substeps;
    for (int i = 0; i < static_cast<int>(substeps); ++i) step_with_backlash(h, v, open);
  } else {
    const Eigen::Vector4d x = x_.head<4>();
    const Eigen::Vector4d k1 = rigid_derivative(x, v, open);
    const Eigen::Vector4d k2 = rigid_derivative(x + (0.5 * dt_s) * k1, v, open);
    const Eigen::Vector4d k3 = rigid_derivative(x + (0.5 * dt_s) * k2, v, open);
    const Eigen::Vector4d k4 = rigid_derivative(x + dt_s * k3, v, open);
    x_.head<4>() = x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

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
    // The motor encoder sits on the motor shaft: with backlash it follows the gearbox output, not
    // the wheel.
    const double side_angle_rad = backlash_ ? x_[kMotorSideAngle] : x_[kWheelAngle] - x_[kTheta];
    counts[kMotorEncoder] = motor_encoder_.counts(params_.gear_ratio * side_angle_rad);
  }
}

double ReactionWheelPendulum::theta_wrapped_rad() const noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double theta = x_[kTheta];
  return theta - kTwoPi * std::floor((theta + std::numbers::pi) / kTwoPi);
}

void ReactionWheelPendulum::reset(std::span<const double> x0) {
  if (x0.size() != state_size_ && !(backlash_ && x0.size() == kStateSize)) {
    throw std::invalid_argument(
        "ReactionWheelPendulum::reset: state has " + std::to_string(x0.size()) +
        " entries; allowed exactly " + std::to_string(state_size_) + (backlash_ ? " (or 4)" : "") +
        " [theta_rad, theta_dot_rad_s, wheel_angle_rad, wheel_speed_rad_s" +
        (backlash_ ? ", motor_side_angle_rad, motor_side_speed_rad_s]" : "]"));
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    if (!std::isfinite(x0[i])) {
      throw std::invalid_argument("ReactionWheelPendulum::reset: " + std::string(kStateNames[i]) +
                                  " is not finite; allowed any finite value");
    }
  }
  for (std::size_t i = 0; i < x0.size(); ++i) x_[static_cast<Eigen::Index>(i)] = x0[i];
  if (x0.size() == kStateSize) {
    x_[kMotorSideAngle] = x_[kWheelAngle] - x_[kTheta];
    x_[kMotorSideSpeed] = x_[kWheelSpeed] - x_[kThetaDot];
  }
  time_s_ = 0.0;
  time_compensation_s_ = 0.0;
  hbridge_.set_duty(0.0);
}

double ReactionWheelPendulum::total_energy_J() const noexcept {
  const double theta_dot = x_[kThetaDot];
  const double wheel_speed = x_[kWheelSpeed];
  double energy = 0.5 * params_.pendulum_inertia_kgm2 * theta_dot * theta_dot +
                  0.5 * params_.wheel_inertia_kgm2 * wheel_speed * wheel_speed +
                  gravity_torque_scale_Nm_ * std::cos(x_[kTheta]);
  if (backlash_) {
    const double side_absolute = x_[kMotorSideSpeed] + theta_dot;
    energy +=
        0.5 * params_.motor_side_inertia_kgm2 * side_absolute * side_absolute +
        backlash_energy_J(params_.backlash, x_[kMotorSideAngle] - (x_[kWheelAngle] - x_[kTheta]));
  }
  return energy;
}

double ReactionWheelPendulum::angular_momentum_Nms() const noexcept {
  double momentum =
      params_.pendulum_inertia_kgm2 * x_[kThetaDot] + params_.wheel_inertia_kgm2 * x_[kWheelSpeed];
  if (backlash_) {
    momentum += params_.motor_side_inertia_kgm2 * (x_[kMotorSideSpeed] + x_[kThetaDot]);
  }
  return momentum;
}

double ReactionWheelPendulum::gravity_torque_Nm() const noexcept {
  return gravity_torque_scale_Nm_ * std::sin(x_[kTheta]);
}

double ReactionWheelPendulum::wheel_speed_relative_rad_s() const noexcept {
  return x_[kWheelSpeed] - x_[kThetaDot];
}

double ReactionWheelPendulum::motor_current_A() const noexcept {
  const double speed = backlash_
                           ? (params_.motor_speed_relative ? x_[kMotorSideSpeed]
                                                           : x_[kMotorSideSpeed] + x_[kThetaDot])
                           : motor_speed_rad_s(x_[kThetaDot], x_[kWheelSpeed]);
  return current_A(hbridge_.voltage_V(), hbridge_.open_circuit(), speed);
}

double ReactionWheelPendulum::motor_torque_Nm() const noexcept {
  const double speed = backlash_
                           ? (params_.motor_speed_relative ? x_[kMotorSideSpeed]
                                                           : x_[kMotorSideSpeed] + x_[kThetaDot])
                           : motor_speed_rad_s(x_[kThetaDot], x_[kWheelSpeed]);
  return motor_.output_torque_Nm(motor_current_A(), speed);
}

}  // namespace hil::plant
