#include "hil/plant/two_wheeled_robot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "hil/plant/two_wheeled_robot_config.hpp"

namespace hil::plant {
namespace {

constexpr std::array<std::string_view, TwoWheeledRobot::kMaxStateSize> kStateNames = {
    "theta_rad", "psi_rad", "theta_dot_rad_s", "psi_dot_rad_s", "motor_current_A"};
constexpr double kMotors = 2.0;
static_assert(std::tuple_size_v<decltype(TwoWheeledRobotData::sensors)> ==
              TwoWheeledRobot::kSensorCount);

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

TwoWheeledRobotModel::TwoWheeledRobotModel(const TwoWheeledRobotParams& p)
    : params(validated(p)),
      a((p.body_mass_kg + wheels(p) * p.wheel_mass_kg) * p.wheel_radius_m * p.wheel_radius_m +
        wheels(p) * p.wheel_inertia_kgm2),
      b(p.body_mass_kg * p.wheel_radius_m * p.com_height_m),
      c(p.body_inertia_kgm2),
      mgl(p.body_mass_kg * p.gravity_m_s2 * p.com_height_m),
      motor(p.motor),
      current_state(motor.has_inductance()),
      state_size(current_state ? 5 : 4),
      hbridge(p.hbridge),
      encoder(p.wheel_encoder),
      imu(p.imu),
      battery_adc(p.battery_adc),
      stiff_rate_1_s(stiff_rate(p)),
      ports(two_wheeled_robot_ports(p)) {}

TwoWheeledRobot::TwoWheeledRobot(const TwoWheeledRobotParams& params)
    : TwoWheeledRobot(std::make_shared<const TwoWheeledRobotModel>(params)) {}

TwoWheeledRobot::TwoWheeledRobot(std::shared_ptr<const TwoWheeledRobotModel> model)
    : model_(std::move(model)) {
  if (model_ == nullptr) {
    throw std::invalid_argument(
        "TwoWheeledRobot: model is null; allowed a built TwoWheeledRobotModel");
  }
  data_.hbridge = model_->hbridge.initial_state();
  reset(std::span<const double>(model_->params.initial_state.data(), 4));
}

TwoWheeledRobotData TwoWheeledRobot::make_data() const {
  return TwoWheeledRobot(model_).data_;
}

std::unique_ptr<PlantSnapshot> TwoWheeledRobot::make_snapshot() const {
  return make_data_snapshot(model_, data_);
}

bool TwoWheeledRobot::save_snapshot(PlantSnapshot& snapshot) const noexcept {
  return save_data_snapshot(snapshot, model_.get(), data_);
}

bool TwoWheeledRobot::restore_snapshot(const PlantSnapshot& snapshot) noexcept {
  return restore_data_snapshot(snapshot, model_.get(), data_);
}

std::span<const std::string_view> TwoWheeledRobot::state_names() const noexcept {
  return {kStateNames.data(), model_->state_size};
}

void TwoWheeledRobot::set_actuators(std::span<const double> duty) noexcept {
  if (!duty.empty()) model_->hbridge.set_duty(data_.hbridge, duty[0]);
}

inline double TwoWheeledRobot::wheel_drive_torque_Nm(double theta_dot, double psi_dot,
                                                     double current_A, double voltage_V,
                                                     bool open_circuit) const noexcept {
  const double motor_speed = model_->params.motor_speed_relative ? theta_dot + psi_dot : theta_dot;
  double current = 0.0;
  if (model_->current_state) {
    current = open_circuit ? 0.0 : current_A;
  } else {
    current = model_->motor.current_A(voltage_V, motor_speed, open_circuit);
  }
  return kMotors * model_->motor.output_torque_Nm(current, motor_speed);
}

inline TwoWheeledRobot::Accelerations TwoWheeledRobot::accelerations(double psi, double psi_dot,
                                                                     double tau_Nm) const noexcept {
  const double s = std::sin(psi);
  const double c = std::cos(psi);
  const double r1 = tau_Nm - model_->b * s * psi_dot * psi_dot;
  const double r2 = model_->mgl * s + tau_Nm;
  const double bc = model_->b * c;
  const double det = model_->a * model_->c - bc * bc;
  return {(model_->c * r1 + bc * r2) / det, (bc * r1 + model_->a * r2) / det};
}

TwoWheeledRobot::State TwoWheeledRobot::derivative(const State& x, double voltage_V,
                                                   bool open_circuit) const noexcept {
  const double tau =
      wheel_drive_torque_Nm(x[kThetaDot], x[kPsiDot], x[kCurrent], voltage_V, open_circuit);
  const Accelerations acc = accelerations(x[kPsi], x[kPsiDot], tau);
  double current_rate = 0.0;
  if (model_->current_state && !open_circuit) {
    const double motor_speed =
        model_->params.motor_speed_relative ? x[kThetaDot] + x[kPsiDot] : x[kThetaDot];
    current_rate = model_->motor.current_rate_A_s(voltage_V, x[kCurrent], motor_speed);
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
  if (x.size() != model_->state_size || dx.size() != model_->state_size || duty.size() != 1)
    return false;
  State xs = State::Zero();
  for (std::size_t i = 0; i < model_->state_size; ++i) xs[static_cast<Eigen::Index>(i)] = x[i];
  const double effective = model_->hbridge.effective_duty_for(duty[0]);
  const bool open = model_->hbridge.open_circuit_for(effective);
  const State d = derivative(xs, data_.hbridge.supply_V() * effective, open);
  for (std::size_t i = 0; i < model_->state_size; ++i) dx[i] = d[static_cast<Eigen::Index>(i)];
  return true;
}

void TwoWheeledRobot::step(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const double v = data_.hbridge.voltage_V();
  const bool open = data_.hbridge.open_circuit();
  // A strong motor (Table 5) makes the back-emf damping a stiff mode (26611 1/s): RK4 is only
  // stable below h |lambda| = 2.78 and accurate well below it, so the step is divided until
  // h |lambda| <= 0.25.
  if (dt_s != data_.substep_dt_s) {
    data_.substeps =
        static_cast<int>(std::max(1.0, std::ceil(dt_s * model_->stiff_rate_1_s / 0.25)));
    data_.substep_dt_s = dt_s;
  }
  const double h = dt_s / data_.substeps;
  if (model_->current_state) {
    for (int i = 0; i < data_.substeps; ++i) {
      const State k1 = derivative(data_.x, v, open);
      const State k2 = derivative(data_.x + (0.5 * h) * k1, v, open);
      const State k3 = derivative(data_.x + (0.5 * h) * k2, v, open);
      const State k4 = derivative(data_.x + h * k3, v, open);
      data_.x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    if (open) data_.x[kCurrent] = 0.0;
  } else {
    // L = 0: the same RK4 on the four mechanical states (fixed-size, no current entry).
    Eigen::Vector4d x = data_.x.head<4>();
    for (int i = 0; i < data_.substeps; ++i) {
      const Eigen::Vector4d k1 = mechanical_derivative(x, v, open);
      const Eigen::Vector4d k2 = mechanical_derivative(x + (0.5 * h) * k1, v, open);
      const Eigen::Vector4d k3 = mechanical_derivative(x + (0.5 * h) * k2, v, open);
      const Eigen::Vector4d k4 = mechanical_derivative(x + h * k3, v, open);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    data_.x.head<4>() = x;
  }

  const double increment = dt_s - data_.time_compensation_s;
  const double new_time = data_.time_s + increment;
  data_.time_compensation_s = (new_time - data_.time_s) - increment;
  data_.time_s = new_time;
  update_sensors();
}

void TwoWheeledRobot::imu_truth(std::array<double, 3>& specific_force_m_s2,
                                std::array<double, 3>& angular_rate_rad_s) const noexcept {
  const double psi = data_.x[kPsi];
  const double psi_dot = data_.x[kPsiDot];
  const Accelerations acc =
      accelerations(psi, psi_dot,
                    wheel_drive_torque_Nm(data_.x[kThetaDot], psi_dot, data_.x[kCurrent],
                                          data_.hbridge.voltage_V(), data_.hbridge.open_circuit()));
  const double psi_ddot = acc.psi_ddot;
  const double s = std::sin(psi);
  const double c = std::cos(psi);
  const double l = model_->params.imu_distance_m;
  // IMU point P = (r theta - l sin psi, r + l cos psi); specific force = a_P - g_vector.
  const double fx =
      model_->params.wheel_radius_m * acc.theta_ddot - l * (psi_ddot * c - psi_dot * psi_dot * s);
  const double fz = -l * (psi_ddot * s + psi_dot * psi_dot * c) + model_->params.gravity_m_s2;
  // Sensor axes: x = (cos psi, sin psi), z = (-sin psi, cos psi) in the world (x, z) plane.
  specific_force_m_s2 = {fx * c + fz * s, 0.0, -fx * s + fz * c};
  // The body turns about +y at -psi_dot (psi is positive leaning towards -x).
  angular_rate_rad_s = {0.0, -psi_dot, 0.0};
}

void TwoWheeledRobot::update_sensors() noexcept {
  const double wheel_relative_rad = data_.x[kTheta] + data_.x[kPsi];
  data_.sensors[kLeftEncoder] = model_->encoder.counts(wheel_relative_rad);
  data_.sensors[kRightEncoder] = data_.sensors[kLeftEncoder];
  // The registers hold between the IMU's samples: the specific force (one more evaluation of the
  // dynamics) is computed only at a sample instant.
  if (model_->imu.sample_due(data_.imu, data_.time_s)) {
    std::array<double, 3> force{}, rate{};
    imu_truth(force, rate);
    model_->imu.update(data_.imu, data_.time_s, force, rate);
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {
    data_.sensors[kAccelX + axis] = data_.imu.accel_raw()[axis];
    data_.sensors[kGyroX + axis] = data_.imu.gyro_raw()[axis];
  }
  data_.sensors[kBatteryAdc] =
      model_->battery_adc.convert(data_.battery_noise, data_.hbridge.supply_V());
}

void TwoWheeledRobot::read_sensors(std::span<int32_t> counts) const noexcept {
  const std::size_t n = std::min(counts.size(), data_.sensors.size());
  for (std::size_t i = 0; i < n; ++i) counts[i] = data_.sensors[i];
}

void TwoWheeledRobot::reset(std::span<const double> x0) {
  if (x0.size() != model_->state_size && x0.size() != 4) {
    throw std::invalid_argument("TwoWheeledRobot::reset: state has " + std::to_string(x0.size()) +
                                " entries; allowed exactly " + std::to_string(model_->state_size) +
                                " [theta_rad, psi_rad, theta_dot_rad_s, psi_dot_rad_s" +
                                (model_->current_state ? ", motor_current_A] (or 4)" : "]"));
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    if (!std::isfinite(x0[i])) {
      throw std::invalid_argument("TwoWheeledRobot::reset: " + std::string(kStateNames[i]) +
                                  " is not finite; allowed any finite value");
    }
  }
  data_.x.setZero();
  for (std::size_t i = 0; i < x0.size(); ++i) data_.x[static_cast<Eigen::Index>(i)] = x0[i];
  data_.time_s = 0.0;
  data_.time_compensation_s = 0.0;
  model_->hbridge.set_duty(data_.hbridge, 0.0);
  model_->imu.reset(data_.imu);
  data_.battery_noise = model_->battery_adc.initial_noise();
  update_sensors();
}

double TwoWheeledRobot::total_energy_J() const noexcept {
  const double th_d = data_.x[kThetaDot];
  const double psi_d = data_.x[kPsiDot];
  double energy = 0.5 * model_->a * th_d * th_d -
                  model_->b * std::cos(data_.x[kPsi]) * th_d * psi_d +
                  0.5 * model_->c * psi_d * psi_d + model_->mgl * std::cos(data_.x[kPsi]);
  if (model_->current_state)
    energy +=
        kMotors * 0.5 * model_->params.motor.inductance_H * data_.x[kCurrent] * data_.x[kCurrent];
  return energy;
}

double TwoWheeledRobot::wheel_momentum_Nms() const noexcept {
  return model_->a * data_.x[kThetaDot] - model_->b * std::cos(data_.x[kPsi]) * data_.x[kPsiDot];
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
