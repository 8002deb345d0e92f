#include "hil/plant/cart_pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hil/plant/cart_pendulum_config.hpp"

namespace hil::plant {
namespace {

constexpr std::array<std::string_view, CartPendulum::kMaxStateSize> kStateNames = {
    "x_m", "x_dot_m_s", "theta_rad", "theta_dot_rad_s", "motor_current_A"};
constexpr int kMaxImpactsPerStep = 16;

const CartPendulumParams& validated(const CartPendulumParams& params) {
  validate_cart_pendulum_params(params);
  return params;
}

double sign_of(double v) noexcept {
  return v < 0.0 ? -1.0 : 1.0;
}

}  // namespace

CartPendulum::CartPendulum(const CartPendulumParams& params)
    : params_(validated(params)),
      m_(params.pendulum_mass_kg()),
      d_(params.com_distance_m()),
      jo_(params.pivot_inertia_kgm2()),
      mgd_(params.pendulum_mass_kg() * params.gravity_m_s2 * params.com_distance_m()),
      motor_(params.motor),
      motor_drive_(params.drive == CartPendulumParams::Drive::kDcMotor),
      current_state_(motor_drive_ && motor_.has_inductance()),
      state_size_(current_state_ ? 5 : 4),
      hbridge_(params.hbridge),
      position_adc_(params.position_adc),
      angle_adc_(params.angle_adc),
      ports_(cart_pendulum_ports(params)) {
  x_.setZero();
  reset(std::span<const double>(params.initial_state.data(), 4));
}

std::span<const std::string_view> CartPendulum::state_names() const noexcept {
  return {kStateNames.data(), state_size_};
}

void CartPendulum::set_actuators(std::span<const double> duty) noexcept {
  if (duty.empty()) return;
  if (motor_drive_) {
    hbridge_.set_duty(duty[0]);
  } else {
    servo_reference_ = std::isnan(duty[0]) ? 0.0 : std::clamp(duty[0], -1.0, 1.0);
  }
}

double CartPendulum::drive_input() const noexcept {
  return motor_drive_ ? hbridge_.voltage_V()
                      : servo_reference_ * params_.servo_reference_m_per_unit;
}

CartPendulum::State CartPendulum::derivative(const State& x, double drive_input, bool open_circuit,
                                             int cart_held, int pendulum_held) const noexcept {
  const double x_dot = x[kXDot];
  const double theta = x[kTheta];
  const double theta_dot = x[kThetaDot];
  const double s = std::sin(theta);
  const double c = std::cos(theta);
  const double bc = m_ * d_ * c;
  // Pendulum row right-hand side: gravity and pivot friction.
  const double f2 = mgd_ * s - params_.pivot_friction_Nms * theta_dot;
  double x_ddot = 0.0;
  double theta_ddot = 0.0;
  double current_rate = 0.0;
  if (motor_drive_) {
    const double pulley_speed = x_dot / params_.pulley_radius_m;
    double current = 0.0;
    if (current_state_) {
      current = open_circuit ? 0.0 : x[kCurrent];
      current_rate =
          open_circuit ? 0.0 : motor_.current_rate_A_s(drive_input, current, pulley_speed);
    } else {
      current = motor_.current_A(drive_input, pulley_speed, open_circuit);
    }
    const double force = motor_.output_torque_Nm(current, pulley_speed) / params_.pulley_radius_m;
    const double f1 =
        force - params_.cart_friction_Ns_m * x_dot + m_ * d_ * s * theta_dot * theta_dot;
    const double mt = params_.cart_mass_kg + m_;
    if (cart_held == 0 && pendulum_held == 0) {
      const double det = mt * jo_ - bc * bc;
      x_ddot = (jo_ * f1 - bc * f2) / det;
      theta_ddot = (mt * f2 - bc * f1) / det;
    } else if (cart_held == 0) {
      x_ddot = f1 / mt;
    } else if (pendulum_held == 0) {
      theta_ddot = f2 / jo_;
    }
  } else {
    if (cart_held == 0) {
      x_ddot = (drive_input - x[kX] - params_.servo_a1_s * x_dot) / params_.servo_a2_s2;
    }
    if (pendulum_held == 0) theta_ddot = (f2 - bc * x_ddot) / jo_;
  }
  State dx;
  dx << (cart_held == 0 ? x_dot : 0.0), x_ddot, (pendulum_held == 0 ? theta_dot : 0.0), theta_ddot,
      current_rate;
  return dx;
}

bool CartPendulum::evaluate_derivative(std::span<const double> x, std::span<const double> duty,
                                       std::span<double> dx) const noexcept {
  if (x.size() != state_size_ || dx.size() != state_size_ || duty.size() != 1) return false;
  State xs = State::Zero();
  for (std::size_t i = 0; i < state_size_; ++i) xs[static_cast<Eigen::Index>(i)] = x[i];
  double input = 0.0;
  bool open = false;
  if (motor_drive_) {
    const double effective = hbridge_.effective_duty_for(duty[0]);
    input = hbridge_.supply_V() * effective;
    open = params_.hbridge.zero_mode == HBridgeParams::ZeroDutyMode::kCoast && effective == 0.0;
  } else {
    input = std::clamp(duty[0], -1.0, 1.0) * params_.servo_reference_m_per_unit;
  }
  const State d = derivative(xs, input, open, 0, 0);
  for (std::size_t i = 0; i < state_size_; ++i) dx[i] = d[static_cast<Eigen::Index>(i)];
  return true;
}

CartPendulum::State CartPendulum::rk4(const State& x, double dt_s) const noexcept {
  const double u = drive_input();
  const bool open = motor_drive_ && hbridge_.open_circuit();
  const State k1 = derivative(x, u, open, cart_held_, pendulum_held_);
  const State k2 = derivative(x + (0.5 * dt_s) * k1, u, open, cart_held_, pendulum_held_);
  const State k3 = derivative(x + (0.5 * dt_s) * k2, u, open, cart_held_, pendulum_held_);
  const State k4 = derivative(x + dt_s * k3, u, open, cart_held_, pendulum_held_);
  return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

void CartPendulum::update_holds() noexcept {
  if (cart_held_ == 0 && pendulum_held_ == 0) return;
  const double u = drive_input();
  const bool open = motor_drive_ && hbridge_.open_circuit();
  // A held body leaves its stop when its free acceleration (the other hold kept) points away.
  if (cart_held_ != 0) {
    const State free = derivative(x_, u, open, 0, pendulum_held_);
    if (free[kXDot] * cart_held_ < 0.0) cart_held_ = 0;
  }
  if (pendulum_held_ != 0) {
    const State free = derivative(x_, u, open, cart_held_, 0);
    if (free[kThetaDot] * pendulum_held_ < 0.0) pendulum_held_ = 0;
  }
}

void CartPendulum::impact_cart(double side) noexcept {
  const double e = params_.cart_restitution;
  const double before = x_[kXDot];
  x_[kX] = side * params_.travel_limit_m;
  x_[kXDot] = -e * before;
  if (pendulum_held_ == 0) {
    const double bc = m_ * d_ * std::cos(x_[kTheta]);
    // The rail's impulse on the cart also turns the pendulum (its pivot is stopped).
    x_[kThetaDot] += (1.0 + e) * before * bc / jo_;
  }
  if (std::abs(x_[kXDot]) < params_.rest_speed) {
    x_[kXDot] = 0.0;
    cart_held_ = static_cast<int>(side);
  }
  ++impacts_;
}

void CartPendulum::impact_pendulum(double side) noexcept {
  const double e = params_.pendulum_restitution;
  const double before = x_[kThetaDot];
  x_[kTheta] = side * params_.angle_limit_rad;
  x_[kThetaDot] = -e * before;
  if (motor_drive_ && cart_held_ == 0) {
    // The stop sits on the cart: its impulse is internal, the cart recoils and the horizontal
    // momentum is unchanged.
    const double bc = m_ * d_ * std::cos(x_[kTheta]);
    x_[kXDot] += (1.0 + e) * before * bc / (params_.cart_mass_kg + m_);
  }
  if (std::abs(x_[kThetaDot]) < params_.rest_speed) {
    x_[kThetaDot] = 0.0;
    pendulum_held_ = static_cast<int>(side);
  }
  ++impacts_;
}

void CartPendulum::step(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  double remaining = dt_s;
  for (int impact = 0; impact <= kMaxImpactsPerStep && remaining > 0.0; ++impact) {
    update_holds();
    const State end = rk4(x_, remaining);
    const bool cart_out = cart_held_ == 0 && std::abs(end[kX]) > params_.travel_limit_m;
    const bool pend_out = pendulum_held_ == 0 && std::abs(end[kTheta]) > params_.angle_limit_rad;
    if ((!cart_out && !pend_out) || impact == kMaxImpactsPerStep) {
      x_ = end;
      if (impact == kMaxImpactsPerStep) {  // pathological: clamp rather than leave the rail
        x_[kX] = std::clamp(x_[kX], -params_.travel_limit_m, params_.travel_limit_m);
        x_[kTheta] = std::clamp(x_[kTheta], -params_.angle_limit_rad, params_.angle_limit_rad);
      }
      break;
    }
    // Earliest crossing time by the Illinois variant of regula falsi on the RK4 step itself,
    // so that the impact lands where the integrator's trajectory meets the stop.
    const auto crossing_time = [&](std::size_t index, double limit, double side) {
      double lo = 0.0, hi = remaining;
      double g_lo = side * x_[static_cast<Eigen::Index>(index)] - limit;
      double g_hi = side * end[static_cast<Eigen::Index>(index)] - limit;
      if (g_lo >= 0.0) return 0.0;
      int kept = 0;
      for (int it = 0; it < 60 && hi - lo > 1e-15 * dt_s; ++it) {
        const double t = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
        const double g = side * rk4(x_, t)[static_cast<Eigen::Index>(index)] - limit;
        if (g > 0.0) {
          hi = t;
          g_hi = g;
          if (kept == -1) g_lo *= 0.5;
          kept = -1;
        } else {
          lo = t;
          g_lo = g;
          if (kept == 1) g_hi *= 0.5;
          kept = 1;
        }
        if (std::abs(g) < 1e-15 * limit) return t;  // on the stop to rounding
      }
      return hi;
    };
    double t_cart = remaining, t_pend = remaining;
    const double cart_side = sign_of(end[kX]);
    const double pend_side = sign_of(end[kTheta]);
    if (cart_out) t_cart = crossing_time(kX, params_.travel_limit_m, cart_side);
    if (pend_out) t_pend = crossing_time(kTheta, params_.angle_limit_rad, pend_side);
    const bool cart_first = cart_out && (!pend_out || t_cart <= t_pend);
    const double t_hit = cart_first ? t_cart : t_pend;
    x_ = rk4(x_, t_hit);
    if (cart_first) {
      impact_cart(cart_side);
    } else {
      impact_pendulum(pend_side);
    }
    remaining -= t_hit;
  }

  const double increment = dt_s - time_compensation_s_;
  const double new_time = time_s_ + increment;
  time_compensation_s_ = (new_time - time_s_) - increment;
  time_s_ = new_time;
  convert_sensors();
}

void CartPendulum::convert_sensors() noexcept {
  sensors_[kPositionAdc] = position_adc_.convert(x_[kX]);
  sensors_[kAngleAdc] = angle_adc_.convert(x_[kTheta]);
}

void CartPendulum::read_sensors(std::span<int32_t> counts) const noexcept {
  const std::size_t n = std::min(counts.size(), sensors_.size());
  for (std::size_t i = 0; i < n; ++i) counts[i] = sensors_[i];
}

void CartPendulum::reset(std::span<const double> x0) {
  if (x0.size() != state_size_) {
    throw std::invalid_argument("CartPendulum::reset: state has " + std::to_string(x0.size()) +
                                " entries; allowed exactly " + std::to_string(state_size_) +
                                " [x_m, x_dot_m_s, theta_rad, theta_dot_rad_s" +
                                (current_state_ ? ", motor_current_A]" : "]"));
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    if (!std::isfinite(x0[i])) {
      throw std::invalid_argument("CartPendulum::reset: " + std::string(kStateNames[i]) +
                                  " is not finite; allowed any finite value");
    }
  }
  if (std::abs(x0[kX]) > params_.travel_limit_m) {
    throw std::invalid_argument("CartPendulum::reset: x_m = " + std::to_string(x0[kX]) +
                                ": outside the travel; allowed [-" +
                                std::to_string(params_.travel_limit_m) + ", " +
                                std::to_string(params_.travel_limit_m) + "]");
  }
  if (std::abs(x0[kTheta]) > params_.angle_limit_rad) {
    throw std::invalid_argument("CartPendulum::reset: theta_rad = " + std::to_string(x0[kTheta]) +
                                ": outside the end stops; allowed [-" +
                                std::to_string(params_.angle_limit_rad) + ", " +
                                std::to_string(params_.angle_limit_rad) + "]");
  }
  x_.setZero();
  for (std::size_t i = 0; i < x0.size(); ++i) x_[static_cast<Eigen::Index>(i)] = x0[i];
  cart_held_ = 0;
  pendulum_held_ = 0;
  impacts_ = 0;
  time_s_ = 0.0;
  time_compensation_s_ = 0.0;
  hbridge_.set_duty(0.0);
  servo_reference_ = 0.0;
  position_adc_.reseed();
  angle_adc_.reseed();
  convert_sensors();
}

double CartPendulum::total_energy_J() const noexcept {
  const double x_dot = x_[kXDot];
  const double theta_dot = x_[kThetaDot];
  const double mt = params_.cart_mass_kg + m_;
  double energy = 0.5 * mt * x_dot * x_dot + m_ * d_ * std::cos(x_[kTheta]) * x_dot * theta_dot +
                  0.5 * jo_ * theta_dot * theta_dot + mgd_ * std::cos(x_[kTheta]);
  if (current_state_) {
    energy += 0.5 * params_.motor.inductance_H * x_[kCurrent] * x_[kCurrent];
  }
  return energy;
}

double CartPendulum::horizontal_momentum_Ns() const noexcept {
  return (params_.cart_mass_kg + m_) * x_[kXDot] + m_ * d_ * std::cos(x_[kTheta]) * x_[kThetaDot];
}

double CartPendulum::tip_position_m() const noexcept {
  return x_[kX] + params_.length_m * std::sin(x_[kTheta]);
}

}  // namespace hil::plant
