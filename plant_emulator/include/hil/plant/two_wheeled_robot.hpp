#pragma once
// Two-wheeled self-balancing robot of seed paper 002 (docs/models.md): two motors on the body drive
// the left and right wheels through TB6612-style bridges fed by the battery.
//
// Lagrange, q = [theta, psi, yaw] (theta the mean wheel angle, psi body pitch in the paper's sign:
// positive leaning towards -x, yaw positive turning left), a = (m_p + w m_r) r^2 + w J_r (w = 2
// wheels, or 1 as in the paper), b = m_p r L, c = J_p (about the axle), and the yaw inertia
// Y(psi) = Y0 + k sin^2(psi), Y0 = m_r W^2/2 + J_r W^2/(2 r^2) + J_r + I_z, k = m_p L^2 + I_x -
// I_z:
//   a th_dd - b cos(psi) psi_dd = tau - b sin(psi) psi_d^2
//   -b cos(psi) th_dd + c psi_dd = m_p g L sin(psi) + k sin(psi) cos(psi) yaw_d^2 + tau
//   Y(psi) yaw_dd = W / (2 r) (tau_R - tau_L) - 2 k sin(psi) cos(psi) psi_d yaw_d
//   tau = tau_L + tau_R,  tau_j = n K_t i_j - B w_j,  i_j = (V_j - n K_e w_j) / R_a,
//   w_L,R = th_d -/+ W / (2 r) yaw_d (+ psi_d: the motors are on the body; or without, paper)
// The motor torque acts on a wheel and its reaction on the body: it enters the pitch rows because
// it works on the relative angle theta_j + psi. With equal duties the yaw stays at rest and the
// pitch rows are the planar model of the paper. Rolling without slip; the body may pass through
// the floor (no ground contact).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "hil/plant/dc_motor.hpp"
#include "hil/plant/h_bridge.hpp"
#include "hil/plant/mpu6050_imu.hpp"
#include "hil/plant/plant.hpp"
#include "hil/plant/plant_ports.hpp"
#include "hil/plant/potentiometer_adc.hpp"
#include "hil/plant/quadrature_encoder.hpp"
#include "hil/plant/two_wheeled_robot_params.hpp"

namespace hil::plant {

// The robot's constants: parameters, derived constants and the parts' models. Immutable once
// built, so that several plants can share one (shared_ptr<const TwoWheeledRobotModel>).
struct TwoWheeledRobotModel {
  // Throws std::invalid_argument if a parameter is out of range
  // (validate_two_wheeled_robot_params).
  explicit TwoWheeledRobotModel(const TwoWheeledRobotParams& params);

  TwoWheeledRobotParams params;
  double a, b, c, mgl;  // the Lagrange coefficients (header comment of TwoWheeledRobot), m_p g L
  double yaw_inertia_upright_kgm2, yaw_inertia_tilt_kgm2;  // Y0 and k (header comment)
  double half_track_per_radius;                            // W / (2 r)
  DcMotor motor;
  bool current_state;
  std::size_t state_size;
  HBridgeModel hbridge;
  QuadratureEncoder encoder;
  Mpu6050Model imu;
  PotentiometerAdcModel battery_adc;
  double stiff_rate_1_s;   // fastest linear decay rate, for the sub-step count
  PortTables<9, 2> ports;  // the declared sensor and actuator ports (plant_ports.hpp)
};

// The robot's mutable part, all that a snapshot holds.
struct TwoWheeledRobotData {
  Eigen::Matrix<double, 8, 1> x = Eigen::Matrix<double, 8, 1>::Zero();
  std::array<HBridgeState, 2> hbridge;  // left, right
  Mpu6050State imu;
  GaussianNoise battery_noise;  // the battery ADC's noise generator
  // Sub-steps for the last dt (recomputed only when dt changes).
  double substep_dt_s = 0.0;
  int substeps = 1;
  std::array<std::int32_t, 9> sensors{};
  // A scenario's external torque on the body about the wheel axle, positive towards +psi (the
  // side gravity's torque m g l sin(psi) is positive on): a push, in the pitch dynamics.
  double disturbance_torque_Nm = 0.0;
  double time_s = 0.0;
  double time_compensation_s = 0.0;
};

class TwoWheeledRobot final : public Plant {
 public:
  // State [theta_rad, psi_rad, theta_dot_rad_s, psi_dot_rad_s, yaw_rad, yaw_rate_rad_s]
  // (+ left_motor_current_A, right_motor_current_A when the motor inductance is > 0). The pitch
  // block comes first, so that the paper's 4-state models index it unchanged.
  static constexpr std::size_t kTheta = 0, kPsi = 1, kThetaDot = 2, kPsiDot = 3, kYaw = 4,
                               kYawRate = 5, kLeftCurrent = 6, kRightCurrent = 7;
  static constexpr std::size_t kPitchStateSize = 4, kMechanicalStateSize = 6;
  static constexpr std::size_t kMaxStateSize = 8;
  static constexpr std::size_t kLeftMotor = 0, kRightMotor = 1;  // actuator channels
  // Sensor channels: wheel encoders, IMU raw registers (int16 as int32), battery ADC code.
  static constexpr std::size_t kLeftEncoder = 0, kRightEncoder = 1, kAccelX = 2, kAccelY = 3,
                               kAccelZ = 4, kGyroX = 5, kGyroY = 6, kGyroZ = 7, kBatteryAdc = 8;
  static constexpr std::size_t kSensorCount = 9;
  using State = Eigen::Matrix<double, 8, 1>;
  using MotorVoltages = std::array<double, 2>;  // left, right at the terminals
  using MotorOpen = std::array<bool, 2>;        // left, right terminals open (coast at zero)

  explicit TwoWheeledRobot(const TwoWheeledRobotParams& params = TwoWheeledRobotParams{});

  std::string_view name() const noexcept override { return "two_wheeled_robot"; }
  std::span<const std::string_view> state_names() const noexcept override;
  std::span<const link::PortDescriptor> sensor_ports() const noexcept override {
    return model_->ports.sensors;
  }
  std::span<const link::PortDescriptor> actuator_ports() const noexcept override {
    return model_->ports.actuators;
  }
  std::size_t actuator_count() const noexcept override { return 2; }  // left, right motor
  std::size_t sensor_count() const noexcept override { return kSensorCount; }
  void set_actuators(std::span<const double> duty) noexcept override;
  std::span<const std::string_view> disturbance_names() const noexcept override;
  void set_disturbances(std::span<const double> loads) noexcept override;
  // supply_V: the battery (both bridges and the battery ADC), e.g. as it sags.
  std::span<const ParameterPort> parameters() const noexcept override;
  void set_parameters(std::span<const double> values) noexcept override;
  // RT-safe, allocation-free. RK4, then encoders, IMU (at its sample rate) and battery ADC.
  void step(double dt_s) noexcept override;
  void read_sensors(std::span<int32_t> counts) const noexcept override;
  std::span<const double> state() const noexcept override {
    return {data_.x.data(), model_->state_size};
  }
  double time_s() const noexcept override { return data_.time_s; }
  void reset(std::span<const double> x0) override;
  double nominal_step_s() const noexcept override { return 1.0 / model_->params.rate_hz; }
  std::size_t input_count() const noexcept override { return 2; }
  bool evaluate_derivative(std::span<const double> x, std::span<const double> duty,
                           std::span<double> dx) const noexcept override;
  double energy_J() const noexcept override { return total_energy_J(); }

  // RT-safe. dx/dt at the motors' terminal voltages (the current entries are 0 and ignored
  // without inductance).
  State derivative(const State& x, const MotorVoltages& voltage_V,
                   const MotorOpen& open_circuit) const noexcept;
  // RT-safe. Battery voltage (both bridges' supply), e.g. as it sags.
  void set_battery_V(double battery_V) noexcept {
    for (auto& bridge : data_.hbridge) model_->hbridge.set_supply_V(bridge, battery_V);
  }

  double total_energy_J() const noexcept;      // 1/2 q_d' M q_d + m_p g L cos(psi) (+ L i^2)
  double wheel_momentum_Nms() const noexcept;  // dT/d(theta_d) = a th_d - b cos(psi) psi_d
  double yaw_momentum_Nms() const noexcept;    // dT/d(yaw_d) = Y(psi) yaw_d
  // Specific force (m/s^2) and angular rate (rad/s) at the IMU, sensor frame (x forward, z up
  // along the body).
  void imu_truth(std::array<double, 3>& specific_force_m_s2,
                 std::array<double, 3>& angular_rate_rad_s) const noexcept;
  const TwoWheeledRobotParams& params() const noexcept { return model_->params; }
  const Mpu6050Model& imu() const noexcept { return model_->imu; }
  const QuadratureEncoder& wheel_encoder() const noexcept { return model_->encoder; }
  const PotentiometerAdcModel& battery_adc() const noexcept { return model_->battery_adc; }

  // Model / data split (snapshot and replay). A plant on a shared model; throws
  // std::invalid_argument if model is null.
  explicit TwoWheeledRobot(std::shared_ptr<const TwoWheeledRobotModel> model);
  const std::shared_ptr<const TwoWheeledRobotModel>& model() const noexcept { return model_; }
  // Setup-time: the data a new plant of this model starts with (storage for save()).
  TwoWheeledRobotData make_data() const;
  // RT-safe, allocation-free: copy the mutable data out / back in (state, time, H-bridge incl.
  // battery voltage, IMU registers, sample clock and noise, battery ADC noise, sensor values).
  void save(TwoWheeledRobotData& out) const noexcept { out = data_; }
  void restore(const TwoWheeledRobotData& in) noexcept { data_ = in; }
  std::unique_ptr<PlantSnapshot> make_snapshot() const override;
  bool save_snapshot(PlantSnapshot& snapshot) const noexcept override;
  bool restore_snapshot(const PlantSnapshot& snapshot) noexcept override;

 private:
  using Mechanical = Eigen::Matrix<double, 6, 1>;
  struct Accelerations {
    double theta_ddot, psi_ddot, yaw_ddot;
  };
  struct MotorSpeeds {
    double left, right;  // rad/s, what the back-emf sees
  };
  struct WheelTorques {
    double left, right;  // N m on each wheel (their reaction on the body)
  };
  inline MotorSpeeds motor_speeds(double theta_dot, double psi_dot, double yaw_rate) const noexcept;
  // The motors' torques; current_A are the state entries, used only with inductance.
  inline WheelTorques wheel_torques(const MotorSpeeds& w, const MotorVoltages& voltage_V,
                                    const MotorOpen& open, double left_current_A,
                                    double right_current_A) const noexcept;
  // The mass-matrix solve of the three Lagrange equations (header comment).
  inline Accelerations accelerations(double psi, double psi_dot, double yaw_rate,
                                     const WheelTorques& tau) const noexcept;
  // derivative() on the 6 mechanical states, for L = 0 (the currents are algebraic): what step()
  // integrates then. These are inline (defined in the .cpp) so that they inline into step();
  // private, so no other translation unit uses them.
  inline Mechanical mechanical_derivative(const Mechanical& x, const MotorVoltages& voltage_V,
                                          const MotorOpen& open) const noexcept;
  MotorVoltages bridge_voltages_V() const noexcept;
  // Y(psi) = Y0 + k sin^2(psi) (header comment), from sin(psi).
  inline double yaw_inertia_kgm2(double sin_psi) const noexcept;
  MotorOpen bridges_open() const noexcept;
  void update_sensors() noexcept;

  std::shared_ptr<const TwoWheeledRobotModel> model_;
  TwoWheeledRobotData data_;
};

// Seed 002 eq. 57-58 exactly as printed, with the parameters (input U in volts on both motors,
// state [theta, psi, theta_d, psi_d]). Ignores both_wheels_inertia / motor_speed_relative.
struct RobotLinearModel {
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
};
RobotLinearModel two_wheeled_robot_paper_linear_model(const TwoWheeledRobotParams& p) noexcept;
// Analytic Jacobian at upright of this model's pitch block (honours both options), input U in
// volts on both motors (the yaw block is decoupled from it at upright).
RobotLinearModel two_wheeled_robot_linear_model(const TwoWheeledRobotParams& p) noexcept;

}  // namespace hil::plant
