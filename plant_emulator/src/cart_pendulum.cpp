#include "hil/plant/cart_pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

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

CartPendulumModel::CartPendulumModel(const CartPendulumParams& p)
    : params(validated(p)),
      m(p.pendulum_mass_kg()),
      d(p.com_distance_m()),
      jo(p.pivot_inertia_kgm2()),
      mgd(p.pendulum_mass_kg() * p.gravity_m_s2 * p.com_distance_m()),
      motor(p.motor),
      motor_drive(p.drive == CartPendulumParams::Drive::kDcMotor),
      current_state(motor_drive && motor.has_inductance()),
      state_size(current_state ? 5 : 4),
      hbridge(p.hbridge),
      position_adc(p.position_adc),
      angle_adc(p.angle_adc),
      cart_switch_at_m(p.travel_limit_m - p.cart_switch_zone_m),
      pendulum_switch_at_rad(p.angle_limit_rad - p.pendulum_switch_zone_rad),
      ports(cart_pendulum_ports(p)) {}

CartPendulum::CartPendulum(const CartPendulumParams& params)
    : CartPendulum(std::make_shared<const CartPendulumModel>(params)) {}

CartPendulum::CartPendulum(std::shared_ptr<const CartPendulumModel> model)
    : model_(std::move(model)) {
  if (model_ == nullptr) {
    throw std::invalid_argument("CartPendulum: model is null; allowed a built CartPendulumModel");
  }
  data_.hbridge = model_->hbridge.initial_state();
  reset(std::span<const double>(model_->params.initial_state.data(), 4));
}

CartPendulumData CartPendulum::make_data() const {
  return CartPendulum(model_).data_;
}

std::unique_ptr<PlantSnapshot> CartPendulum::make_snapshot() const {
  return make_data_snapshot(model_, data_);
}

bool CartPendulum::save_snapshot(PlantSnapshot& snapshot) const noexcept {
  return save_data_snapshot(snapshot, model_.get(), data_);
}

bool CartPendulum::restore_snapshot(const PlantSnapshot& snapshot) noexcept {
  return restore_data_snapshot(snapshot, model_.get(), data_);
}

std::span<const std::string_view> CartPendulum::state_names() const noexcept {
  return {kStateNames.data(), model_->state_size};
}

void CartPendulum::set_actuators(std::span<const double> duty) noexcept {
  if (duty.empty()) return;
  if (model_->motor_drive) {
    model_->hbridge.set_duty(data_.hbridge, duty[0]);
  } else {
    data_.servo_reference = std::isnan(duty[0]) ? 0.0 : std::clamp(duty[0], -1.0, 1.0);
  }
}

namespace {
constexpr std::array<std::string_view, 2> kDisturbanceNames{"cart_force_N", "pendulum_torque_Nm"};
}  // namespace

std::span<const std::string_view> CartPendulum::disturbance_names() const noexcept {
  return model_->motor_drive ? std::span<const std::string_view>(kDisturbanceNames)
                             : std::span<const std::string_view>(kDisturbanceNames).subspan(1);
}

void CartPendulum::set_disturbances(std::span<const double> loads) noexcept {
  const std::span<const std::string_view> names = disturbance_names();
  for (std::size_t i = 0; i < loads.size() && i < names.size(); ++i) {
    if (!std::isfinite(loads[i])) continue;
    (names[i] == kDisturbanceNames[0] ? data_.disturbance_force_N : data_.disturbance_torque_Nm) =
        loads[i];
  }
}

namespace {
constexpr std::array<ParameterPort, 3> kParameters{{{"pivot_friction_Nms", 0.0, 100.0},
                                                    {"supply_V", 0.0, 1000.0},
                                                    {"cart_friction_Ns_m", 0.0, 1000.0}}};
}  // namespace

std::span<const ParameterPort> CartPendulum::parameters() const noexcept {
  return model_->motor_drive ? std::span<const ParameterPort>(kParameters)
                             : std::span<const ParameterPort>(kParameters).first(1);
}

void CartPendulum::set_parameters(std::span<const double> values) noexcept {
  const std::size_t n = std::min(values.size(), parameters().size());
  if (n > 0)
    data_.pivot_friction_Nms = parameter_or_preset(values[0], model_->params.pivot_friction_Nms);
  if (n > 1)
    model_->hbridge.set_supply_V(data_.hbridge,
                                 parameter_or_preset(values[1], model_->hbridge.params().supply_V));
  if (n > 2)
    data_.cart_friction_Ns_m = parameter_or_preset(values[2], model_->params.cart_friction_Ns_m);
}

double CartPendulum::drive_input() const noexcept {
  return model_->motor_drive ? data_.hbridge.voltage_V()
                             : data_.servo_reference * model_->params.servo_reference_m_per_unit;
}

CartPendulum::State CartPendulum::derivative(const State& x, double drive_input, bool open_circuit,
                                             int cart_held, int pendulum_held) const noexcept {
  const double x_dot = x[kXDot];
  const double theta = x[kTheta];
  const double theta_dot = x[kThetaDot];
  const double s = std::sin(theta);
  const double c = std::cos(theta);
  const double bc = model_->m * model_->d * c;
  // Pendulum row right-hand side: gravity, pivot friction and a scenario's torque.
  const double f2 =
      model_->mgd * s - data_.pivot_friction_Nms * theta_dot + data_.disturbance_torque_Nm;
  double x_ddot = 0.0;
  double theta_ddot = 0.0;
  double current_rate = 0.0;
  if (model_->motor_drive) {
    const double pulley_speed = x_dot / model_->params.pulley_radius_m;
    double current = 0.0;
    if (model_->current_state) {
      current = open_circuit ? 0.0 : x[kCurrent];
      current_rate =
          open_circuit ? 0.0 : model_->motor.current_rate_A_s(drive_input, current, pulley_speed);
    } else {
      current = model_->motor.current_A(drive_input, pulley_speed, open_circuit);
    }
    const double force =
        model_->motor.output_torque_Nm(current, pulley_speed) / model_->params.pulley_radius_m;
    const double f1 = force - data_.cart_friction_Ns_m * x_dot +
                      model_->m * model_->d * s * theta_dot * theta_dot + data_.disturbance_force_N;
    const double mt = model_->params.cart_mass_kg + model_->m;
    if (cart_held == 0 && pendulum_held == 0) {
      const double det = mt * model_->jo - bc * bc;
      x_ddot = (model_->jo * f1 - bc * f2) / det;
      theta_ddot = (mt * f2 - bc * f1) / det;
    } else if (cart_held == 0) {
      x_ddot = f1 / mt;
    } else if (pendulum_held == 0) {
      theta_ddot = f2 / model_->jo;
    }
  } else {
    if (cart_held == 0) {
      x_ddot =
          (drive_input - x[kX] - model_->params.servo_a1_s * x_dot) / model_->params.servo_a2_s2;
    }
    if (pendulum_held == 0) theta_ddot = (f2 - bc * x_ddot) / model_->jo;
  }
  State dx;
  dx << (cart_held == 0 ? x_dot : 0.0), x_ddot, (pendulum_held == 0 ? theta_dot : 0.0), theta_ddot,
      current_rate;
  return dx;
}

bool CartPendulum::evaluate_derivative(std::span<const double> x, std::span<const double> duty,
                                       std::span<double> dx) const noexcept {
  if (x.size() != model_->state_size || dx.size() != model_->state_size || duty.size() != 1)
    return false;
  State xs = State::Zero();
  for (std::size_t i = 0; i < model_->state_size; ++i) xs[static_cast<Eigen::Index>(i)] = x[i];
  double input = 0.0;
  bool open = false;
  if (model_->motor_drive) {
    const double effective = model_->hbridge.effective_duty_for(duty[0]);
    input = data_.hbridge.supply_V() * effective;
    open = model_->hbridge.open_circuit_for(effective);
  } else {
    input = std::clamp(duty[0], -1.0, 1.0) * model_->params.servo_reference_m_per_unit;
  }
  const State d = derivative(xs, input, open, 0, 0);
  for (std::size_t i = 0; i < model_->state_size; ++i) dx[i] = d[static_cast<Eigen::Index>(i)];
  return true;
}

CartPendulum::State CartPendulum::rk4(const State& x, double dt_s) const noexcept {
  const double u = drive_input();
  const bool open = model_->motor_drive && data_.hbridge.open_circuit();
  const State k1 = derivative(x, u, open, data_.cart_held, data_.pendulum_held);
  const State k2 = derivative(x + (0.5 * dt_s) * k1, u, open, data_.cart_held, data_.pendulum_held);
  const State k3 = derivative(x + (0.5 * dt_s) * k2, u, open, data_.cart_held, data_.pendulum_held);
  const State k4 = derivative(x + dt_s * k3, u, open, data_.cart_held, data_.pendulum_held);
  return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

void CartPendulum::update_holds() noexcept {
  if (data_.cart_held == 0 && data_.pendulum_held == 0) return;
  const double u = drive_input();
  const bool open = model_->motor_drive && data_.hbridge.open_circuit();
  // A held body leaves its stop when its free acceleration (the other hold kept) points away.
  if (data_.cart_held != 0) {
    const State free = derivative(data_.x, u, open, 0, data_.pendulum_held);
    if (free[kXDot] * data_.cart_held < 0.0) data_.cart_held = 0;
  }
  if (data_.pendulum_held != 0) {
    const State free = derivative(data_.x, u, open, data_.cart_held, 0);
    if (free[kThetaDot] * data_.pendulum_held < 0.0) data_.pendulum_held = 0;
  }
}

void CartPendulum::impact_cart(double side) noexcept {
  const double e = model_->params.cart_restitution;
  const double before = data_.x[kXDot];
  data_.x[kX] = side * model_->params.travel_limit_m;
  data_.x[kXDot] = -e * before;
  data_.switches_touched |= side < 0 ? kCartNegativeStop : kCartPositiveStop;
  if (data_.pendulum_held == 0) {
    const double bc = model_->m * model_->d * std::cos(data_.x[kTheta]);
    // The rail's impulse on the cart also turns the pendulum (its pivot is stopped).
    data_.x[kThetaDot] += (1.0 + e) * before * bc / model_->jo;
  }
  if (std::abs(data_.x[kXDot]) < model_->params.rest_speed) {
    data_.x[kXDot] = 0.0;
    data_.cart_held = static_cast<int>(side);
  }
  ++data_.impacts;
}

void CartPendulum::impact_pendulum(double side) noexcept {
  const double e = model_->params.pendulum_restitution;
  const double before = data_.x[kThetaDot];
  data_.x[kTheta] = side * model_->params.angle_limit_rad;
  data_.x[kThetaDot] = -e * before;
  data_.switches_touched |= side < 0 ? kPendulumNegativeStop : kPendulumPositiveStop;
  if (model_->motor_drive && data_.cart_held == 0) {
    // The stop sits on the cart: its impulse is internal, the cart recoils and the horizontal
    // momentum is unchanged.
    const double bc = model_->m * model_->d * std::cos(data_.x[kTheta]);
    data_.x[kXDot] += (1.0 + e) * before * bc / (model_->params.cart_mass_kg + model_->m);
  }
  if (std::abs(data_.x[kThetaDot]) < model_->params.rest_speed) {
    data_.x[kThetaDot] = 0.0;
    data_.pendulum_held = static_cast<int>(side);
  }
  ++data_.impacts;
}

void CartPendulum::step(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  double remaining = dt_s;
  for (int impact = 0; impact <= kMaxImpactsPerStep && remaining > 0.0; ++impact) {
    update_holds();
    const State end = rk4(data_.x, remaining);
    const bool cart_out = data_.cart_held == 0 && std::abs(end[kX]) > model_->params.travel_limit_m;
    const bool pend_out =
        data_.pendulum_held == 0 && std::abs(end[kTheta]) > model_->params.angle_limit_rad;
    if ((!cart_out && !pend_out) || impact == kMaxImpactsPerStep) {
      data_.x = end;
      if (impact == kMaxImpactsPerStep) {  // pathological: clamp rather than leave the rail
        data_.x[kX] =
            std::clamp(data_.x[kX], -model_->params.travel_limit_m, model_->params.travel_limit_m);
        data_.x[kTheta] = std::clamp(data_.x[kTheta], -model_->params.angle_limit_rad,
                                     model_->params.angle_limit_rad);
      }
      break;
    }
    // Earliest crossing time by the Illinois variant of regula falsi on the RK4 step itself,
    // so that the impact lands where the integrator's trajectory meets the stop.
    const auto crossing_time = [&](std::size_t index, double limit, double side) {
      double lo = 0.0, hi = remaining;
      double g_lo = side * data_.x[static_cast<Eigen::Index>(index)] - limit;
      double g_hi = side * end[static_cast<Eigen::Index>(index)] - limit;
      if (g_lo >= 0.0) return 0.0;
      int kept = 0;
      for (int it = 0; it < 60 && hi - lo > 1e-15 * dt_s; ++it) {
        const double t = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
        const double g = side * rk4(data_.x, t)[static_cast<Eigen::Index>(index)] - limit;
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
    if (cart_out) t_cart = crossing_time(kX, model_->params.travel_limit_m, cart_side);
    if (pend_out) t_pend = crossing_time(kTheta, model_->params.angle_limit_rad, pend_side);
    const bool cart_first = cart_out && (!pend_out || t_cart <= t_pend);
    const double t_hit = cart_first ? t_cart : t_pend;
    data_.x = rk4(data_.x, t_hit);
    if (cart_first) {
      impact_cart(cart_side);
    } else {
      impact_pendulum(pend_side);
    }
    remaining -= t_hit;
  }

  const double increment = dt_s - data_.time_compensation_s;
  const double new_time = data_.time_s + increment;
  data_.time_compensation_s = (new_time - data_.time_s) - increment;
  data_.time_s = new_time;
  convert_sensors();
}

void CartPendulum::convert_sensors() noexcept {
  data_.sensors[kPositionAdc] = model_->position_adc.convert(data_.position_noise, data_.x[kX]);
  data_.sensors[kAngleAdc] = model_->angle_adc.convert(data_.angle_noise, data_.x[kTheta]);
  // A switch closes in a zone before its stop; an impact inside the step closes it too, so that a
  // bounce shorter than a step is still seen.
  std::uint32_t switches = data_.switches_touched;
  const double x = data_.x[kX], theta = data_.x[kTheta];
  if (x <= -model_->cart_switch_at_m) switches |= kCartNegativeStop;
  if (x >= model_->cart_switch_at_m) switches |= kCartPositiveStop;
  if (theta <= -model_->pendulum_switch_at_rad) switches |= kPendulumNegativeStop;
  if (theta >= model_->pendulum_switch_at_rad) switches |= kPendulumPositiveStop;
  data_.sensors[kEndStopSwitches] = static_cast<std::int32_t>(switches);
  data_.switches_touched = 0;
}

void CartPendulum::read_sensors(std::span<int32_t> counts) const noexcept {
  const std::size_t n = std::min(counts.size(), data_.sensors.size());
  for (std::size_t i = 0; i < n; ++i) counts[i] = data_.sensors[i];
}

void CartPendulum::reset(std::span<const double> x0) {
  // The mechanical state alone (4) starts the motor current at 0 A, as the robot's reset does: the
  // constructor passes the preset's 4-entry initial state whatever the drive (issue 15).
  if (x0.size() != model_->state_size && x0.size() != 4) {
    throw std::invalid_argument("CartPendulum::reset: state has " + std::to_string(x0.size()) +
                                " entries; allowed exactly " + std::to_string(model_->state_size) +
                                " [x_m, x_dot_m_s, theta_rad, theta_dot_rad_s" +
                                (model_->current_state ? ", motor_current_A] (or 4)" : "]"));
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    if (!std::isfinite(x0[i])) {
      throw std::invalid_argument("CartPendulum::reset: " + std::string(kStateNames[i]) +
                                  " is not finite; allowed any finite value");
    }
  }
  if (std::abs(x0[kX]) > model_->params.travel_limit_m) {
    throw std::invalid_argument("CartPendulum::reset: x_m = " + std::to_string(x0[kX]) +
                                ": outside the travel; allowed [-" +
                                std::to_string(model_->params.travel_limit_m) + ", " +
                                std::to_string(model_->params.travel_limit_m) + "]");
  }
  if (std::abs(x0[kTheta]) > model_->params.angle_limit_rad) {
    throw std::invalid_argument("CartPendulum::reset: theta_rad = " + std::to_string(x0[kTheta]) +
                                ": outside the end stops; allowed [-" +
                                std::to_string(model_->params.angle_limit_rad) + ", " +
                                std::to_string(model_->params.angle_limit_rad) + "]");
  }
  data_.x.setZero();
  for (std::size_t i = 0; i < x0.size(); ++i) data_.x[static_cast<Eigen::Index>(i)] = x0[i];
  data_.cart_held = 0;
  data_.pendulum_held = 0;
  data_.impacts = 0;
  data_.disturbance_force_N = 0.0;
  data_.disturbance_torque_Nm = 0.0;
  data_.pivot_friction_Nms = model_->params.pivot_friction_Nms;
  data_.cart_friction_Ns_m = model_->params.cart_friction_Ns_m;
  model_->hbridge.set_supply_V(data_.hbridge, model_->hbridge.params().supply_V);
  data_.time_s = 0.0;
  data_.time_compensation_s = 0.0;
  model_->hbridge.set_duty(data_.hbridge, 0.0);
  data_.servo_reference = 0.0;
  data_.position_noise = model_->position_adc.initial_noise();
  data_.angle_noise = model_->angle_adc.initial_noise();
  convert_sensors();
}

double CartPendulum::total_energy_J() const noexcept {
  const double x_dot = data_.x[kXDot];
  const double theta_dot = data_.x[kThetaDot];
  const double mt = model_->params.cart_mass_kg + model_->m;
  double energy = 0.5 * mt * x_dot * x_dot +
                  model_->m * model_->d * std::cos(data_.x[kTheta]) * x_dot * theta_dot +
                  0.5 * model_->jo * theta_dot * theta_dot +
                  model_->mgd * std::cos(data_.x[kTheta]);
  if (model_->current_state) {
    energy += 0.5 * model_->params.motor.inductance_H * data_.x[kCurrent] * data_.x[kCurrent];
  }
  return energy;
}

double CartPendulum::horizontal_momentum_Ns() const noexcept {
  return (model_->params.cart_mass_kg + model_->m) * data_.x[kXDot] +
         model_->m * model_->d * std::cos(data_.x[kTheta]) * data_.x[kThetaDot];
}

double CartPendulum::tip_position_m() const noexcept {
  return data_.x[kX] + model_->params.length_m * std::sin(data_.x[kTheta]);
}

}  // namespace hil::plant
