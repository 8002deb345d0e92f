#include "hil/plant/reaction_wheel_pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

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

RwpModel::RwpModel(const RwpParams& p)
    : params(validated(p)),
      gravity_torque_scale_Nm(p.total_mass_kg() * p.gravity_m_s2 * p.com_distance_m),
      motor(motor_params(p)),
      backlash(p.backlash.dead_band_rad > 0.0),
      state_size(backlash ? ReactionWheelPendulum::kBacklashStateSize
                          : ReactionWheelPendulum::kStateSize),
      hbridge(p.hbridge),
      pendulum_encoder(p.pendulum_encoder),
      motor_encoder(p.motor_encoder),
      contact_omega_rad_s(
          backlash ? std::sqrt(p.backlash.contact_stiffness_Nm_rad *
                               (1.0 / p.motor_side_inertia_kgm2 + 1.0 / p.wheel_inertia_kgm2))
                   : 0.0),
      ports(rwp_ports(p)) {}

ReactionWheelPendulum::ReactionWheelPendulum(const RwpParams& params)
    : ReactionWheelPendulum(std::make_shared<const RwpModel>(params)) {}

ReactionWheelPendulum::ReactionWheelPendulum(std::shared_ptr<const RwpModel> model)
    : model_(std::move(model)) {
  if (model_ == nullptr) {
    throw std::invalid_argument("ReactionWheelPendulum: model is null; allowed a built RwpModel");
  }
  data_ = make_data();
}

RwpData ReactionWheelPendulum::make_data() const {
  RwpData data;
  for (std::size_t i = 0; i < kStateSize; ++i)
    data.x[static_cast<Eigen::Index>(i)] = model_->params.initial_state[i];
  // Gearbox output starts engaged with the wheel, at the centre of the play.
  data.x[kMotorSideAngle] = data.x[kWheelAngle] - data.x[kTheta];
  data.x[kMotorSideSpeed] = data.x[kWheelSpeed] - data.x[kThetaDot];
  data.hbridge = model_->hbridge.initial_state();
  data.pivot_friction_Nms = model_->params.pivot_friction_Nms;
  return data;
}

std::unique_ptr<PlantSnapshot> ReactionWheelPendulum::make_snapshot() const {
  return make_data_snapshot(model_, data_);
}

bool ReactionWheelPendulum::save_snapshot(PlantSnapshot& snapshot) const noexcept {
  return save_data_snapshot(snapshot, model_.get(), data_);
}

bool ReactionWheelPendulum::restore_snapshot(const PlantSnapshot& snapshot) noexcept {
  return restore_data_snapshot(snapshot, model_.get(), data_);
}

std::span<const std::string_view> ReactionWheelPendulum::state_names() const noexcept {
  return {kStateNames.data(), model_->state_size};
}

void ReactionWheelPendulum::set_actuators(std::span<const double> duty) noexcept {
  if (!duty.empty()) model_->hbridge.set_duty(data_.hbridge, duty[0]);
}

namespace {
constexpr std::array<std::string_view, 1> kDisturbanceNames{"pendulum_torque_Nm"};
}  // namespace

std::span<const std::string_view> ReactionWheelPendulum::disturbance_names() const noexcept {
  return kDisturbanceNames;
}

void ReactionWheelPendulum::set_disturbances(std::span<const double> loads) noexcept {
  if (!loads.empty() && std::isfinite(loads[0])) data_.disturbance_torque_Nm = loads[0];
}

namespace {
constexpr std::array<ParameterPort, 3> kParameters{
    {{"supply_V", 0.0, 1000.0}, {"pivot_friction_Nms", 0.0, 100.0}, {"payload_kg", 0.0, 10.0}}};
}  // namespace

std::span<const ParameterPort> ReactionWheelPendulum::parameters() const noexcept {
  return kParameters;
}

void ReactionWheelPendulum::set_parameters(std::span<const double> values) noexcept {
  if (values.size() > 0)
    model_->hbridge.set_supply_V(data_.hbridge,
                                 parameter_or_preset(values[0], model_->hbridge.params().supply_V));
  if (values.size() > 1)
    data_.pivot_friction_Nms = parameter_or_preset(values[1], model_->params.pivot_friction_Nms);
  if (values.size() > 2) data_.payload_kg = parameter_or_preset(values[2], 0.0);
}

inline double ReactionWheelPendulum::motor_speed_rad_s(double theta_dot,
                                                       double wheel_speed) const noexcept {
  return model_->params.motor_speed_relative ? wheel_speed - theta_dot : wheel_speed;
}

inline double ReactionWheelPendulum::current_A(double voltage_V, bool open_circuit,
                                               double motor_speed) const noexcept {
  // Armature inductance is neglected (the paper gives none; L/R_a of small coreless motors is far
  // below the 5 ms control period).
  return model_->motor.current_A(voltage_V, motor_speed, open_circuit);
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
  const double tau = model_->motor.output_torque_Nm(current, motor_speed);
  const double theta_ddot =
      (gravity_torque_Nm_per_sin() * std::sin(theta) - data_.pivot_friction_Nms * theta_dot - tau +
       data_.disturbance_torque_Nm) /
      pendulum_inertia_kgm2();
  const double wheel_accel = tau / model_->params.wheel_inertia_kgm2;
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
  const double motor_speed =
      model_->params.motor_speed_relative ? side_speed : side_speed + theta_dot;
  const double current = current_A(voltage_V, open_circuit, motor_speed);
  const double tau_motor = model_->motor.output_torque_Nm(current, motor_speed);
  const double deflection = x[kMotorSideAngle] - (x[kWheelAngle] - theta);
  const double deflection_rate = side_speed - (wheel_speed - theta_dot);
  const double tau_contact =
      backlash_torque_Nm(model_->params.backlash, deflection, deflection_rate);
  const double theta_ddot =
      (gravity_torque_Nm_per_sin() * std::sin(theta) - data_.pivot_friction_Nms * theta_dot -
       tau_motor + data_.disturbance_torque_Nm) /
      pendulum_inertia_kgm2();
  BacklashState dx;
  dx << theta_dot, theta_ddot, wheel_speed, tau_contact / model_->params.wheel_inertia_kgm2,
      side_speed, (tau_motor - tau_contact) / model_->params.motor_side_inertia_kgm2 - theta_ddot;
  return dx;
}

bool ReactionWheelPendulum::evaluate_derivative(std::span<const double> x,
                                                std::span<const double> duty,
                                                std::span<double> dx) const noexcept {
  if (x.size() != model_->state_size || dx.size() != model_->state_size || duty.size() != 1)
    return false;
  const double effective = model_->hbridge.effective_duty_for(duty[0]);
  const double voltage = data_.hbridge.supply_V() * effective;
  const bool open = model_->hbridge.open_circuit_for(effective);
  if (model_->backlash) {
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
  const double half = 0.5 * model_->params.backlash.dead_band_rad;
  return deflection > half ? 1 : (deflection < -half ? -1 : 0);
}

void ReactionWheelPendulum::step_with_backlash(double dt_s, double voltage_V,
                                               bool open_circuit) noexcept {
  // The contact torque has a kink where the teeth meet or part; RK4 across it would lose two
  // orders. Each step is split at those instants (regula falsi on the RK4 step itself), so that
  // every piece is smooth.
  constexpr int kMaxSplits = 8;
  const double half = 0.5 * model_->params.backlash.dead_band_rad;
  double remaining = dt_s;
  for (int split = 0; remaining > 0.0; ++split) {
    const int side0 = contact_side(data_.x);
    const BacklashState end = rk4_with_backlash(data_.x, remaining, voltage_V, open_circuit);
    if (contact_side(end) == side0 || split == kMaxSplits) {
      data_.x = end;
      return;
    }
    // g < 0 before the event, > 0 after: leaving a contact (side0 != 0) or entering one.
    const auto g = [&](const BacklashState& x) {
      const double deflection = x[kMotorSideAngle] - (x[kWheelAngle] - x[kTheta]);
      return side0 != 0 ? half - side0 * deflection : std::abs(deflection) - half;
    };
    double lo = 0.0, hi = remaining, g_lo = g(data_.x), g_hi = g(end);
    int kept = 0;
    for (int it = 0; it < 60 && hi - lo > 1e-15 * dt_s && g_lo < 0.0; ++it) {
      const double t = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
      const double gt = g(rk4_with_backlash(data_.x, t, voltage_V, open_circuit));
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
    data_.x = rk4_with_backlash(data_.x, hi, voltage_V, open_circuit);
    remaining -= hi;
  }
}

void ReactionWheelPendulum::step(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const double v = data_.hbridge.voltage_V();
  const bool open = data_.hbridge.open_circuit();
  if (model_->backlash) {
    // The contact is a stiff spring (frequency contact_omega_): RK4 loses energy as
    // (h omega)^6 per step, so the step is divided until h omega <= 0.015 (1e-7 of the energy over
    // 10 s of continuous rattling).
    const double substeps = std::max(1.0, std::ceil(dt_s * model_->contact_omega_rad_s / 0.015));
    const double h = dt_s / substeps;
    for (int i = 0; i < static_cast<int>(substeps); ++i) step_with_backlash(h, v, open);
  } else {
    const Eigen::Vector4d x = data_.x.head<4>();
    const Eigen::Vector4d k1 = rigid_derivative(x, v, open);
    const Eigen::Vector4d k2 = rigid_derivative(x + (0.5 * dt_s) * k1, v, open);
    const Eigen::Vector4d k3 = rigid_derivative(x + (0.5 * dt_s) * k2, v, open);
    const Eigen::Vector4d k4 = rigid_derivative(x + dt_s * k3, v, open);
    data_.x.head<4>() = x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

  const double increment = dt_s - data_.time_compensation_s;
  const double new_time = data_.time_s + increment;
  data_.time_compensation_s = (new_time - data_.time_s) - increment;
  data_.time_s = new_time;
}

void ReactionWheelPendulum::read_sensors(std::span<int32_t> counts) const noexcept {
  if (counts.size() > kPendulumEncoder) {
    counts[kPendulumEncoder] = model_->pendulum_encoder.counts(data_.x[kTheta]);
  }
  if (counts.size() > kMotorEncoder) {
    // The motor encoder sits on the motor shaft: with backlash it follows the gearbox output, not
    // the wheel.
    const double side_angle_rad =
        model_->backlash ? data_.x[kMotorSideAngle] : data_.x[kWheelAngle] - data_.x[kTheta];
    counts[kMotorEncoder] =
        model_->motor_encoder.counts(model_->params.gear_ratio * side_angle_rad);
  }
}

double ReactionWheelPendulum::theta_wrapped_rad() const noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double theta = data_.x[kTheta];
  return theta - kTwoPi * std::floor((theta + std::numbers::pi) / kTwoPi);
}

void ReactionWheelPendulum::reset(std::span<const double> x0) {
  if (x0.size() != model_->state_size && !(model_->backlash && x0.size() == kStateSize)) {
    throw std::invalid_argument(
        "ReactionWheelPendulum::reset: state has " + std::to_string(x0.size()) +
        " entries; allowed exactly " + std::to_string(model_->state_size) +
        (model_->backlash ? " (or 4)" : "") +
        " [theta_rad, theta_dot_rad_s, wheel_angle_rad, wheel_speed_rad_s" +
        (model_->backlash ? ", motor_side_angle_rad, motor_side_speed_rad_s]" : "]"));
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    if (!std::isfinite(x0[i])) {
      throw std::invalid_argument("ReactionWheelPendulum::reset: " + std::string(kStateNames[i]) +
                                  " is not finite; allowed any finite value");
    }
  }
  for (std::size_t i = 0; i < x0.size(); ++i) data_.x[static_cast<Eigen::Index>(i)] = x0[i];
  if (x0.size() == kStateSize) {
    data_.x[kMotorSideAngle] = data_.x[kWheelAngle] - data_.x[kTheta];
    data_.x[kMotorSideSpeed] = data_.x[kWheelSpeed] - data_.x[kThetaDot];
  }
  data_.time_s = 0.0;
  data_.time_compensation_s = 0.0;
  model_->hbridge.set_duty(data_.hbridge, 0.0);
  data_.disturbance_torque_Nm = 0.0;
  data_.pivot_friction_Nms = model_->params.pivot_friction_Nms;
  data_.payload_kg = 0.0;
  model_->hbridge.set_supply_V(data_.hbridge, model_->hbridge.params().supply_V);
}

double ReactionWheelPendulum::total_energy_J() const noexcept {
  const double theta_dot = data_.x[kThetaDot];
  const double wheel_speed = data_.x[kWheelSpeed];
  double energy = 0.5 * pendulum_inertia_kgm2() * theta_dot * theta_dot +
                  0.5 * model_->params.wheel_inertia_kgm2 * wheel_speed * wheel_speed +
                  gravity_torque_Nm_per_sin() * std::cos(data_.x[kTheta]);
  if (model_->backlash) {
    const double side_absolute = data_.x[kMotorSideSpeed] + theta_dot;
    energy +=
        0.5 * model_->params.motor_side_inertia_kgm2 * side_absolute * side_absolute +
        backlash_energy_J(model_->params.backlash,
                          data_.x[kMotorSideAngle] - (data_.x[kWheelAngle] - data_.x[kTheta]));
  }
  return energy;
}

double ReactionWheelPendulum::angular_momentum_Nms() const noexcept {
  double momentum = pendulum_inertia_kgm2() * data_.x[kThetaDot] +
                    model_->params.wheel_inertia_kgm2 * data_.x[kWheelSpeed];
  if (model_->backlash) {
    momentum +=
        model_->params.motor_side_inertia_kgm2 * (data_.x[kMotorSideSpeed] + data_.x[kThetaDot]);
  }
  return momentum;
}

double ReactionWheelPendulum::gravity_torque_Nm() const noexcept {
  return gravity_torque_Nm_per_sin() * std::sin(data_.x[kTheta]);
}

double ReactionWheelPendulum::wheel_speed_relative_rad_s() const noexcept {
  return data_.x[kWheelSpeed] - data_.x[kThetaDot];
}

double ReactionWheelPendulum::motor_current_A() const noexcept {
  const double speed =
      model_->backlash
          ? (model_->params.motor_speed_relative ? data_.x[kMotorSideSpeed]
                                                 : data_.x[kMotorSideSpeed] + data_.x[kThetaDot])
          : motor_speed_rad_s(data_.x[kThetaDot], data_.x[kWheelSpeed]);
  return current_A(data_.hbridge.voltage_V(), data_.hbridge.open_circuit(), speed);
}

double ReactionWheelPendulum::motor_torque_Nm() const noexcept {
  const double speed =
      model_->backlash
          ? (model_->params.motor_speed_relative ? data_.x[kMotorSideSpeed]
                                                 : data_.x[kMotorSideSpeed] + data_.x[kThetaDot])
          : motor_speed_rad_s(data_.x[kThetaDot], data_.x[kWheelSpeed]);
  return model_->motor.output_torque_Nm(motor_current_A(), speed);
}

}  // namespace hil::plant
