#include "hil/plant/two_wheeled_robot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hil/plant/two_wheeled_robot_config.hpp"

namespace hil::plant {
namespace {

constexpr std::array<std::string_view, TwoWheeledRobot::kMaxStateSize> kStateNames = {
    "theta_rad", "psi_rad", "theta_dot_rad_s", "psi_dot_rad_s", "motor_current_A"};
constexpr double kMotors = 2.0;

const TwoWheeledRobotParams& validated(const TwoWheeledRobotParams& params) {
  validate_two_wheeled_robot_params(params);
  return params;
}

double wheels(const TwoWheeledRobotParams& p) {
  return p.both_wheels_inertia ? 2.0 : 1.0;
}

// Fastest decay rate of the linearised model: the velocity block's trace (its damping, dominated by
// the back-emf) and, with inductance, R / L.
double stiff_rate(const TwoWheeledRobotParams& p) {
  const auto m = two_wheeled_robot_linear_model(p);
  double rate = std::abs(m.A(2, 2) + m.A(3, 3));
  if (p.motor.inductance_H > 0.0) {
    rate = std::max(rate, p.motor.resistance_ohm / p.motor.inductance_H);
  }
  return rate;
}

}  // namespace

TwoWheeledRobot::TwoWheeledRobot(const TwoWheeledRobotParams& params)
    : params_(validated(params)),
      a_((params.body_mass_kg + wheels(params) * params.wheel_mass_kg) * params.wheel_radius_m *
             params.wheel_radius_m +
         wheels(params) * params.wheel_inertia_kgm2),
      b_(params.body_mass_kg * params.wheel_radius_m * params.com_height_m),
      c_(params.body_inertia_kgm2),
      mgl_(params.body_mass_kg * params.gravity_m_s2 * params.com_height_m),
      motor_(params.motor),
      current_state_(motor_.has_inductance()),
      state_size_(current_state_ ? 5 : 4),
      hbridge_(params.hbridge),
      encoder_(params.wheel_encoder),
      imu_(params.imu),
      battery_adc_(params.battery_adc),
      stiff_rate_1_s_(stiff_rate(params)),
      ports_(two_wheeled_robot_ports(params)) {
  x_.setZero();
  reset(std::span<const double>(params.initial_state.data(), 4));
}

std::span<const std::string_view> TwoWheeledRobot::state_names() const noexcept {
  return {kStateNames.data(), state_size_};
}

void TwoWheeledRobot::set_actuators(std::span<const double> duty) noexcept {
  if (!duty.empty()) hbridge_.set_duty(duty[0]);
}

inline double TwoWheeledRobot::wheel_drive_torque_Nm(double theta_dot, double psi_dot,
                                                     double current_A, double voltage_V,
                                                     bool open_circuit) const noexcept {
  const double motor_speed = params_.motor_speed_relative ? theta_dot + psi_dot : theta_dot;
  double current = 0.0;
  if (current_state_) {
    current = open_circuit ? 0.0 : current_A;
  } else {
    current = motor_.current_A(voltage_V, motor_speed, open_circuit);
  }
  return kMotors * motor_.output_torque_Nm(current, motor_speed);
}

inline TwoWheeledRobot::Accelerations TwoWheeledRobot::accelerations(double psi, double psi_dot,
                                                                     double tau_Nm) const noexcept {
  const double s = std::sin(psi);
  const double c = std::cos(psi);
  const double r1 = tau_Nm - b_ * s * psi_dot * psi_dot;
  const double r2 = mgl_ * s + tau_Nm;
  const double bc = b_ * c;
  const double det = a_ * c_ - bc * bc;
  return {(c_ * r1 + bc * r2) / det, (bc * r1 + a_ * r2) / det};
}

TwoWheeledRobot::State TwoWheeledRobot::derivative(const State& x, double voltage_V,
                                                   bool open_circuit) const noexcept {
  const double tau =
      wheel_drive_torque_Nm(x[kThetaDot], x[kPsiDot], x[kCurrent], voltage_V, open_circuit);
  const Accelerations acc = accelerations(x[kPsi], x[kPsiDot], tau);
  double current_rate = 0.0;
  if (current_state_ && !open_circuit) {
    const double motor_speed =
        params_.motor_speed_relative ? x[kThetaDot] + x[kPsiDot] : x[kThetaDot];
    current_rate = motor_.current_rate_A_s(voltage_V, x[kCurrent], motor_speed);
  }
  State dx;
  dx << x[kThetaDot], x[kPsiDot], acc.theta_ddot, acc.psi_ddot, current_rate;
  return dx;
}

inline Eigen::Vector4d TwoWheeledRobot::mechanical_derivative(const Eigen::Vector4d& x,
                                                              double voltage_V,
                                                              bool open_circuit) const noexcept {
  const double tau = wheel_drive_torque_Nm(x[kThetaDot], x[kPsiDot], 0.0, voltage_V, open_circuit);
  const Accelerations acc = accelerations(x[kPsi], x[kPsiDot], tau);
  return {x[kThetaDot], x[kPsiDot], acc.theta_ddot, acc.psi_ddot};
}

bool TwoWheeledRobot::evaluate_derivative(std::span<const double> x, std::span<const double> duty,
                                          std::span<double> dx) const noexcept {
  if (x.size() != state_size_ || dx.size() != state_size_ || duty.size() != 1) return false;
  State xs = State::Zero();
  for (std::size_t i = 0; i < state_size_; ++i) xs[static_cast<Eigen::Index>(i)] = x[i];
  const double effective = hbridge_.effective_duty_for(duty[0]);
  const bool open =
      params_.hbridge.zero_mode == HBridgeParams::ZeroDutyMode::kCoast && effective == 0.0;
  const State d = derivative(xs, hbridge_.supply_V() * effective, open);
  for (std::size_t i = 0; i < state_size_; ++i) dx[i] = d[static_cast<Eigen::Index>(i)];
  return true;
}

void TwoWheeledRobot::step(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const double v = hbridge_.voltage_V();
  const bool open = hbridge_.open_circuit();
  // A strong motor (Table 5) makes the back-emf damping a stiff mode (26611 1/s): RK4 is only
  // stable below h |lambda| = 2.78 and accurate well below it, so the step is divided until
  // h |lambda| <= 0.25.
  if (dt_s != substep_dt_s_) {
    substeps_ = static_cast<int>(std::max(1.0, std::ceil(dt_s * stiff_rate_1_s_ / 0.25)));
    substep_dt_s_ = dt_s;
  }
  const double h = dt_s / substeps_;
  if (current_state_) {
    for (int i = 0; i < substeps_; ++i) {
      const State k1 = derivative(x_, v, open);
      const State k2 = derivative(x_ + (0.5 * h) * k1, v, open);
      const State k3 = derivative(x_ + (0.5 * h) * k2, v, open);
      const State k4 = derivative(x_ + h * k3, v, open);
      x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    if (open) x_[kCurrent] = 0.0;
  } else {
    // L = 0: the same RK4 on the four mechanical states (fixed-size, no current entry).
    Eigen::Vector4d x = x_.head<4>();
    for (int i = 0; i < substeps_; ++i) {
      const Eigen::Vector4d k1 = mechanical_derivative(x, v, open);
      const Eigen::Vector4d k2 = mechanical_derivative(x + (0.5 * h) * k1, v, open);
      const Eigen::Vector4d k3 = mechanical_derivative(x + (0.5 * h) * k2, v, open);
      const Eigen::Vector4d k4 = mechanical_derivative(x + h * k3, v, open);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    x_.head<4>() = x;
  }

  const double increment = dt_s - time_compensation_s_;
  const double new_time = time_s_ + increment;
  time_compensation_s_ = (new_time - time_s_) - increment;
  time_s_ = new_time;
  update_sensors();
}

void TwoWheeledRobot::imu_truth(std::array<double, 3>& specific_force_m_s2,
                                std::array<double, 3>& angular_rate_rad_s) const noexcept {
  const double psi = x_[kPsi];
  const double psi_dot = x_[kPsiDot];
  const Accelerations acc =
      accelerations(psi, psi_dot,
                    wheel_drive_torque_Nm(x_[kThetaDot], psi_dot, x_[kCurrent],
                                          hbridge_.voltage_V(), hbridge_.open_circuit()));
  const double psi_ddot = acc.psi_ddot;
  const double s = std::sin(psi);
  const double c = std::cos(psi);
  const double l = params_.imu_distance_m;
  // IMU point P = (r theta - l sin psi, r + l cos psi); specific force = a_P - g_vector.
  const double fx =
      params_.wheel_radius_m * acc.theta_ddot - l * (psi_ddot * c - psi_dot * psi_dot * s);
  const double fz = -l * (psi_ddot * s + psi_dot * psi_dot * c) + params_.gravity_m_s2;
  // Sensor axes: x = (cos psi, sin psi), z = (-sin psi, cos psi) in the world (x, z) plane.
  specific_force_m_s2 = {fx * c + fz * s, 0.0, -fx * s + fz * c};
  // The body turns about +y at -psi_dot (psi is positive leaning towards -x).
  angular_rate_rad_s = {0.0, -psi_dot, 0.0};
}

void TwoWheeledRobot::update_sensors() noexcept {
  const double wheel_relative_rad = x_[kTheta] + x_[kPsi];
  sensors_[kLeftEncoder] = encoder_.counts(wheel_relative_rad);
  sensors_[kRightEncoder] = sensors_[kLeftEncoder];
  // The registers hold between the IMU's samples: the specific force (one more evaluation of the
  // dynamics) is computed only at a sample instant.
  if (imu_.sample_due(time_s_)) {
    std::array<double, 3> force{}, rate{};
    imu_truth(force, rate);
    imu_.update(time_s_, force, rate);
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {
    sensors_[kAccelX + axis] = imu_.accel_raw()[axis];
    sensors_[kGyroX + axis] = imu_.gyro_raw()[axis];
  }
  sensors_[kBatteryAdc] = battery_adc_.convert(hbridge_.supply_V());
}

void TwoWheeledRobot::read_sensors(std::span<int32_t> counts) const noexcept {
  const std::size_t n = std::min(counts.size(), sensors_.size());
  for (std::size_t i = 0; i < n; ++i) counts[i] = sensors_[i];
}

void TwoWheeledRobot::reset(std::span<const double> x0) {
  if (x0.size() != state_size_ && x0.size() != 4) {
    throw std::invalid_argument("TwoWheeledRobot::reset: state has " + std::to_string(x0.size()) +
                                " entries; allowed exactly " + std::to_string(state_size_) +
                                " [theta_rad, psi_rad, theta_dot_rad_s, psi_dot_rad_s" +
                                (current_state_ ? ", motor_current_A] (or 4)" : "]"));
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    if (!std::isfinite(x0[i])) {
      throw std::invalid_argument("TwoWheeledRobot::reset: " + std::string(kStateNames[i]) +
                                  " is not finite; allowed any finite value");
    }
  }
  x_.setZero();
  for (std::size_t i = 0; i < x0.size(); ++i) x_[static_cast<Eigen::Index>(i)] = x0[i];
  time_s_ = 0.0;
  time_compensation_s_ = 0.0;
  hbridge_.set_duty(0.0);
  imu_.reset();
  battery_adc_.reseed();
  update_sensors();
}

double TwoWheeledRobot::total_energy_J() const noexcept {
  const double th_d = x_[kThetaDot];
  const double psi_d = x_[kPsiDot];
  double energy = 0.5 * a_ * th_d * th_d - b_ * std::cos(x_[kPsi]) * th_d * psi_d +
                  0.5 * c_ * psi_d * psi_d + mgl_ * std::cos(x_[kPsi]);
  if (current_state_)
    energy += kMotors * 0.5 * params_.motor.inductance_H * x_[kCurrent] * x_[kCurrent];
  return energy;
}

double TwoWheeledRobot::wheel_momentum_Nms() const noexcept {
  return a_ * x_[kThetaDot] - b_ * std::cos(x_[kPsi]) * x_[kPsiDot];
}

RobotLinearModel two_wheeled_robot_paper_linear_model(const TwoWheeledRobotParams& p) noexcept {
  const double g = p.gravity_m_s2, L = p.com_height_m, r = p.wheel_radius_m;
  const double mp = p.body_mass_kg, mr = p.wheel_mass_kg, Jp = p.body_inertia_kgm2,
               Jr = p.wheel_inertia_kgm2;
  const double n = p.motor.gear_ratio, kt = p.motor.torque_constant_Nm_A, ke = p.motor.back_emf_V_s,
               Ra = p.motor.resistance_ohm;
  // The common denominator of eq. 57-58.
  const double den = -L * L * r * r * mp * mp + Jp * (Jr + r * r * (mp + mr));
  RobotLinearModel m;
  m.A.setZero();
  m.A(0, 2) = 1.0;
  m.A(1, 3) = 1.0;
  m.A(2, 1) = g * L * L * r * mp * mp / den;
  m.A(2, 2) = (-2 * n * Jp * ke * kt - 2 * L * n * r * ke * kt * mp) / (den * Ra);
  m.A(3, 1) = (g * L * Jr * mp * Ra + L * r * r * mp * (g * mp + g * mr) * Ra) / (den * Ra);
  m.A(3, 2) = (-2 * n * Jr * ke * kt - 2 * n * r * ke * kt * ((L + r) * mp + r * mr)) / (den * Ra);
  m.B << 0.0, 0.0, (2 * n * Jp * kt + 2 * L * n * r * kt * mp) / (den * Ra),
      (2 * n * Jr * kt + 2 * n * r * kt * ((L + r) * mp + r * mr)) / (den * Ra);
  return m;
}

RobotLinearModel two_wheeled_robot_linear_model(const TwoWheeledRobotParams& p) noexcept {
  const double w = wheels(p);
  const double r = p.wheel_radius_m;
  const double a = (p.body_mass_kg + w * p.wheel_mass_kg) * r * r + w * p.wheel_inertia_kgm2;
  const double b = p.body_mass_kg * r * p.com_height_m;
  const double c = p.body_inertia_kgm2;
  const double mgl = p.body_mass_kg * p.gravity_m_s2 * p.com_height_m;
  const double det = a * c - b * b;
  const double n = p.motor.gear_ratio;
  // tau = k_u U - k_w w_m for both motors together.
  const double k_u = kMotors * n * p.motor.torque_constant_Nm_A / p.motor.resistance_ohm;
  const double k_w = kMotors * (n * n * p.motor.torque_constant_Nm_A * p.motor.back_emf_V_s /
                                    p.motor.resistance_ohm +
                                p.motor.viscous_friction_Nms);
  const double rel = p.motor_speed_relative ? 1.0 : 0.0;
  RobotLinearModel m;
  m.A.setZero();
  m.A(0, 2) = 1.0;
  m.A(1, 3) = 1.0;
  m.A(2, 1) = b * mgl / det;
  m.A(2, 2) = -(c + b) * k_w / det;
  m.A(2, 3) = -(c + b) * k_w * rel / det;
  m.A(3, 1) = a * mgl / det;
  m.A(3, 2) = -(a + b) * k_w / det;
  m.A(3, 3) = -(a + b) * k_w * rel / det;
  m.B << 0.0, 0.0, (c + b) * k_u / det, (a + b) * k_u / det;
  return m;
}

}  // namespace hil::plant
