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
    "theta_rad", "psi_rad",        "theta_dot_rad_s",      "psi_dot_rad_s",
    "yaw_rad",   "yaw_rate_rad_s", "left_motor_current_A", "right_motor_current_A"};
constexpr double kMotors = 2.0;  // in the pitch block's linear model: both motors at the same U
static_assert(std::tuple_size_v<decltype(TwoWheeledRobotData::sensors)> ==
              TwoWheeledRobot::kSensorCount);

const TwoWheeledRobotParams& validated(const TwoWheeledRobotParams& params) {
  validate_two_wheeled_robot_params(params);
  return params;
}

double wheels(const TwoWheeledRobotParams& p) {
  return p.both_wheels_inertia ? 2.0 : 1.0;
}

// Fastest decay rate of the linearised model: the pitch velocity block's trace (its damping,
// dominated by the back-emf), the yaw's back-emf damping and, with inductance, R / L.
double stiff_rate(const TwoWheeledRobotParams& p) {
  const auto m = two_wheeled_robot_linear_model(p);
  double rate = std::abs(m.A(2, 2) + m.A(3, 3));
  const double n = p.motor.gear_ratio;
  const double k_w =
      n * n * p.motor.torque_constant_Nm_A * p.motor.back_emf_V_s / p.motor.resistance_ohm +
      p.motor.viscous_friction_Nms;
  const double g = p.track_width_m / (2 * p.wheel_radius_m);
  rate = std::max(rate,
                  2 * g * g * k_w /
                      std::min(robot_yaw_inertia_upright_kgm2(p),
                               robot_yaw_inertia_upright_kgm2(p) + robot_yaw_inertia_tilt_kgm2(p)));
  if (p.motor.inductance_H > 0.0) {
    rate = std::max(rate, p.motor.resistance_ohm / p.motor.inductance_H);
  }
  return rate;
}

}  // namespace

double robot_yaw_inertia_upright_kgm2(const TwoWheeledRobotParams& p) noexcept {
  const double w = p.track_width_m, r = p.wheel_radius_m;
  return p.wheel_mass_kg * w * w / 2 + p.wheel_inertia_kgm2 * w * w / (2 * r * r) +
         p.wheel_inertia_kgm2 + p.body_yaw_inertia_kgm2;
}

double robot_yaw_inertia_tilt_kgm2(const TwoWheeledRobotParams& p) noexcept {
  return p.body_mass_kg * p.com_height_m * p.com_height_m + p.body_roll_inertia_kgm2 -
         p.body_yaw_inertia_kgm2;
}

inline double TwoWheeledRobot::yaw_inertia_kgm2(double sin_psi) const noexcept {
  return model_->yaw_inertia_upright_kgm2 + model_->yaw_inertia_tilt_kgm2 * sin_psi * sin_psi;
}

TwoWheeledRobotModel::TwoWheeledRobotModel(const TwoWheeledRobotParams& p)
    : params(validated(p)),
      a((p.body_mass_kg + wheels(p) * p.wheel_mass_kg) * p.wheel_radius_m * p.wheel_radius_m +
        wheels(p) * p.wheel_inertia_kgm2),
      b(p.body_mass_kg * p.wheel_radius_m * p.com_height_m),
      c(p.body_inertia_kgm2),
      mgl(p.body_mass_kg * p.gravity_m_s2 * p.com_height_m),
      yaw_inertia_upright_kgm2(robot_yaw_inertia_upright_kgm2(p)),
      yaw_inertia_tilt_kgm2(robot_yaw_inertia_tilt_kgm2(p)),
      half_track_per_radius(p.track_width_m / (2 * p.wheel_radius_m)),
      motor(p.motor),
      current_state(motor.has_inductance()),
      state_size(current_state ? TwoWheeledRobot::kMaxStateSize
                               : TwoWheeledRobot::kMechanicalStateSize),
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
  data_.hbridge = {model_->hbridge.initial_state(), model_->hbridge.initial_state()};
  reset(model_->params.initial_state);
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
  for (std::size_t j = 0; j < std::min<std::size_t>(duty.size(), 2); ++j)
    model_->hbridge.set_duty(data_.hbridge[j], duty[j]);
}

namespace {
constexpr std::array<std::string_view, 1> kDisturbanceNames{"body_torque_Nm"};
}  // namespace

std::span<const std::string_view> TwoWheeledRobot::disturbance_names() const noexcept {
  return kDisturbanceNames;
}

void TwoWheeledRobot::set_disturbances(std::span<const double> loads) noexcept {
  if (!loads.empty() && std::isfinite(loads[0])) data_.disturbance_torque_Nm = loads[0];
}

namespace {
constexpr std::array<ParameterPort, 1> kParameters{{{"supply_V", 0.0, 1000.0}}};
}  // namespace

std::span<const ParameterPort> TwoWheeledRobot::parameters() const noexcept {
  return kParameters;
}

void TwoWheeledRobot::set_parameters(std::span<const double> values) noexcept {
  if (!values.empty())
    set_battery_V(parameter_or_preset(values[0], model_->hbridge.params().supply_V));
}

TwoWheeledRobot::MotorVoltages TwoWheeledRobot::bridge_voltages_V() const noexcept {
  return {data_.hbridge[0].voltage_V(), data_.hbridge[1].voltage_V()};
}

TwoWheeledRobot::MotorOpen TwoWheeledRobot::bridges_open() const noexcept {
  return {data_.hbridge[0].open_circuit(), data_.hbridge[1].open_circuit()};
}

inline TwoWheeledRobot::MotorSpeeds TwoWheeledRobot::motor_speeds(double theta_dot, double psi_dot,
                                                                  double yaw_rate) const noexcept {
  const double body = model_->params.motor_speed_relative ? psi_dot : 0.0;
  const double turn = model_->half_track_per_radius * yaw_rate;
  return {theta_dot - turn + body, theta_dot + turn + body};
}

inline TwoWheeledRobot::WheelTorques TwoWheeledRobot::wheel_torques(
    const MotorSpeeds& w, const MotorVoltages& voltage_V, const MotorOpen& open,
    double left_current_A, double right_current_A) const noexcept {
  const DcMotor& m = model_->motor;
  double left = 0.0, right = 0.0;
  if (model_->current_state) {
    left = open[0] ? 0.0 : left_current_A;
    right = open[1] ? 0.0 : right_current_A;
  } else {
    left = m.current_A(voltage_V[0], w.left, open[0]);
    right = m.current_A(voltage_V[1], w.right, open[1]);
  }
  return {m.output_torque_Nm(left, w.left), m.output_torque_Nm(right, w.right)};
}

inline TwoWheeledRobot::Accelerations TwoWheeledRobot::accelerations(
    double psi, double psi_dot, double yaw_rate, const WheelTorques& tau) const noexcept {
  const double s = std::sin(psi);
  const double c = std::cos(psi);
  const double tau_sum = tau.left + tau.right;
  const double k = model_->yaw_inertia_tilt_kgm2;
  const double r1 = tau_sum - model_->b * s * psi_dot * psi_dot;
  // The body row: the motors' reaction, gravity, the tilt's yaw coupling and a scenario's torque
  // on the body (psi is oriented so that the wheel relative to the body is theta + psi: the
  // motors' torque does work on both rows with the same sign).
  const double r2 =
      model_->mgl * s + k * s * c * yaw_rate * yaw_rate + tau_sum + data_.disturbance_torque_Nm;
  const double bc = model_->b * c;
  const double det = model_->a * model_->c - bc * bc;
  const double yaw_inertia = yaw_inertia_kgm2(s);
  const double yaw_ddot = (model_->half_track_per_radius * (tau.right - tau.left) -
                           2.0 * k * s * c * psi_dot * yaw_rate) /
                          yaw_inertia;
  return {(model_->c * r1 + bc * r2) / det, (bc * r1 + model_->a * r2) / det, yaw_ddot};
}

TwoWheeledRobot::State TwoWheeledRobot::derivative(const State& x, const MotorVoltages& voltage_V,
                                                   const MotorOpen& open) const noexcept {
  const MotorSpeeds w = motor_speeds(x[kThetaDot], x[kPsiDot], x[kYawRate]);
  const WheelTorques tau = wheel_torques(w, voltage_V, open, x[kLeftCurrent], x[kRightCurrent]);
  const Accelerations acc = accelerations(x[kPsi], x[kPsiDot], x[kYawRate], tau);
  double left_rate = 0.0, right_rate = 0.0;
  if (model_->current_state) {
    if (!open[0]) left_rate = model_->motor.current_rate_A_s(voltage_V[0], x[kLeftCurrent], w.left);
    if (!open[1])
      right_rate = model_->motor.current_rate_A_s(voltage_V[1], x[kRightCurrent], w.right);
  }
  State dx;
  dx << x[kThetaDot], x[kPsiDot], acc.theta_ddot, acc.psi_ddot, x[kYawRate], acc.yaw_ddot,
      left_rate, right_rate;
  return dx;
}

inline TwoWheeledRobot::Mechanical TwoWheeledRobot::mechanical_derivative(
    const Mechanical& x, const MotorVoltages& voltage_V, const MotorOpen& open) const noexcept {
  const MotorSpeeds w = motor_speeds(x[kThetaDot], x[kPsiDot], x[kYawRate]);
  const WheelTorques tau = wheel_torques(w, voltage_V, open, 0.0, 0.0);
  const Accelerations acc = accelerations(x[kPsi], x[kPsiDot], x[kYawRate], tau);
  Mechanical dx;
  dx << x[kThetaDot], x[kPsiDot], acc.theta_ddot, acc.psi_ddot, x[kYawRate], acc.yaw_ddot;
  return dx;
}

bool TwoWheeledRobot::evaluate_derivative(std::span<const double> x, std::span<const double> duty,
                                          std::span<double> dx) const noexcept {
  if (x.size() != model_->state_size || dx.size() != model_->state_size || duty.size() != 2)
    return false;
  State xs = State::Zero();
  for (std::size_t i = 0; i < model_->state_size; ++i) xs[static_cast<Eigen::Index>(i)] = x[i];
  MotorVoltages v{};
  MotorOpen open{};
  for (std::size_t j = 0; j < 2; ++j) {
    const double effective = model_->hbridge.effective_duty_for(duty[j]);
    open[j] = model_->hbridge.open_circuit_for(effective);
    v[j] = data_.hbridge[j].supply_V() * effective;
  }
  const State d = derivative(xs, v, open);
  for (std::size_t i = 0; i < model_->state_size; ++i) dx[i] = d[static_cast<Eigen::Index>(i)];
  return true;
}

void TwoWheeledRobot::step(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const MotorVoltages v = bridge_voltages_V();
  const MotorOpen open = bridges_open();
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
    if (open[0]) data_.x[kLeftCurrent] = 0.0;
    if (open[1]) data_.x[kRightCurrent] = 0.0;
  } else {
    // L = 0: the same RK4 on the six mechanical states (fixed-size, no current entries).
    Mechanical x = data_.x.head<6>();
    for (int i = 0; i < data_.substeps; ++i) {
      const Mechanical k1 = mechanical_derivative(x, v, open);
      const Mechanical k2 = mechanical_derivative(x + (0.5 * h) * k1, v, open);
      const Mechanical k3 = mechanical_derivative(x + (0.5 * h) * k2, v, open);
      const Mechanical k4 = mechanical_derivative(x + h * k3, v, open);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    data_.x.head<6>() = x;
  }

  const double increment = dt_s - data_.time_compensation_s;
  const double new_time = data_.time_s + increment;
  data_.time_compensation_s = (new_time - data_.time_s) - increment;
  data_.time_s = new_time;
  update_sensors();
}

void TwoWheeledRobot::imu_truth(std::array<double, 3>& specific_force_m_s2,
                                std::array<double, 3>& angular_rate_rad_s) const noexcept {
  const auto& x = data_.x;
  const double psi = x[kPsi], psi_dot = x[kPsiDot], yaw_rate = x[kYawRate];
  const WheelTorques tau =
      wheel_torques(motor_speeds(x[kThetaDot], psi_dot, yaw_rate), bridge_voltages_V(),
                    bridges_open(), x[kLeftCurrent], x[kRightCurrent]);
  const Accelerations acc = accelerations(psi, psi_dot, yaw_rate, tau);
  const double psi_ddot = acc.psi_ddot;
  const double s = std::sin(psi);
  const double c = std::cos(psi);
  const double l = model_->params.imu_distance_m;
  const double v = model_->params.wheel_radius_m * x[kThetaDot];
  // IMU point P = (-l sin psi, 0, l cos psi) from the axle centre in the heading frame (x forward,
  // y left, z up), which turns at yaw_rate while the axle centre moves at v along x. a_P in that
  // frame, with the Coriolis and centripetal terms of the turn; specific force = a_P - g_vector.
  const double fx = model_->params.wheel_radius_m * acc.theta_ddot -
                    l * (psi_ddot * c - psi_dot * psi_dot * s) + yaw_rate * yaw_rate * l * s;
  const double fy = v * yaw_rate + l * (-acc.yaw_ddot * s - 2.0 * yaw_rate * psi_dot * c);
  const double fz = -l * (psi_ddot * s + psi_dot * psi_dot * c) + model_->params.gravity_m_s2;
  // Sensor axes: x = (cos psi, 0, sin psi), y = the axle (left), z = (-sin psi, 0, cos psi).
  specific_force_m_s2 = {fx * c + fz * s, fy, -fx * s + fz * c};
  // The body turns about +y at -psi_dot (psi is positive leaning towards -x) and about the
  // vertical at yaw_rate.
  angular_rate_rad_s = {yaw_rate * s, -psi_dot, yaw_rate * c};
}

void TwoWheeledRobot::update_sensors() noexcept {
  // Each wheel relative to the body: its own angle (theta -/+ W/(2 r) yaw) plus psi.
  const double turn_rad = model_->half_track_per_radius * data_.x[kYaw];
  const double mean_relative_rad = data_.x[kTheta] + data_.x[kPsi];
  data_.sensors[kLeftEncoder] = model_->encoder.counts(mean_relative_rad - turn_rad);
  data_.sensors[kRightEncoder] = model_->encoder.counts(mean_relative_rad + turn_rad);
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
      model_->battery_adc.convert(data_.battery_noise, data_.hbridge[0].supply_V());
}

void TwoWheeledRobot::read_sensors(std::span<int32_t> counts) const noexcept {
  const std::size_t n = std::min(counts.size(), data_.sensors.size());
  for (std::size_t i = 0; i < n; ++i) counts[i] = data_.sensors[i];
}

void TwoWheeledRobot::reset(std::span<const double> x0) {
  if (x0.size() != model_->state_size && x0.size() != kMechanicalStateSize &&
      x0.size() != kPitchStateSize) {
    throw std::invalid_argument(
        "TwoWheeledRobot::reset: state has " + std::to_string(x0.size()) +
        " entries; allowed 4 [theta_rad, psi_rad, theta_dot_rad_s, psi_dot_rad_s], 6 (+ yaw_rad, "
        "yaw_rate_rad_s)" +
        (model_->current_state ? " or 8 (+ left_motor_current_A, right_motor_current_A)" : ""));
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
  data_.disturbance_torque_Nm = 0.0;
  for (auto& bridge : data_.hbridge) {
    model_->hbridge.set_duty(bridge, 0.0);
    model_->hbridge.set_supply_V(bridge, model_->hbridge.params().supply_V);
  }
  model_->imu.reset(data_.imu);
  data_.battery_noise = model_->battery_adc.initial_noise();
  update_sensors();
}

double TwoWheeledRobot::total_energy_J() const noexcept {
  const double th_d = data_.x[kThetaDot];
  const double psi_d = data_.x[kPsiDot];
  const double yaw_d = data_.x[kYawRate];
  const double yaw_inertia = yaw_inertia_kgm2(std::sin(data_.x[kPsi]));
  double energy = 0.5 * model_->a * th_d * th_d -
                  model_->b * std::cos(data_.x[kPsi]) * th_d * psi_d +
                  0.5 * model_->c * psi_d * psi_d + 0.5 * yaw_inertia * yaw_d * yaw_d +
                  model_->mgl * std::cos(data_.x[kPsi]);
  if (model_->current_state) {
    const double il = data_.x[kLeftCurrent], ir = data_.x[kRightCurrent];
    energy += 0.5 * model_->params.motor.inductance_H * (il * il + ir * ir);
  }
  return energy;
}

double TwoWheeledRobot::yaw_momentum_Nms() const noexcept {
  return yaw_inertia_kgm2(std::sin(data_.x[kPsi])) * data_.x[kYawRate];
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
