#pragma once
// Reaction-wheel inverted pendulum of seed paper 000 (docs/models.md): a pendulum on a pivot with a
// geared DC motor on its body spinning a wheel; the motor's reaction torque balances the pendulum.
//
//   J_p theta_dd = M g d sin(theta) - B_p theta_d - tau      (pendulum about the pivot)
//   J_w omega_w_d = tau                                       (wheel, absolute speed omega_w)
//   tau = n K_t i - B_motor omega_m,   i = (V - n K_v omega_m) / R_a   (i = 0 when open-circuit)
//   omega_m = omega_w - theta_d (motor_speed_relative) or omega_w (the paper's simplification)
//
// With backlash (params.backlash.dead_band_rad > 0) the gearbox output is a body of its own
// (inertia J_m, angle s and speed w_s relative to the pendulum) coupled to the wheel through the
// backlash contact tau_c(delta), delta = s - (wheel_angle - theta):
//   J_p theta_dd = M g d sin(theta) - B_p theta_d - tau_m,   tau_m = n K_t i - B_motor omega_m
//   J_m (w_s_d + theta_dd) = tau_m - tau_c,   J_w omega_w_d = tau_c,   omega_m = w_s (+ theta_d)
//
// theta = 0 is upright; positive theta is the direction in which gravity's torque M g d sin(theta)
// is positive (the paper's eq. 1). A positive voltage accelerates the wheel positively and, by
// reaction, the pendulum negatively.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "hil/plant/dc_motor.hpp"
#include "hil/plant/h_bridge.hpp"
#include "hil/plant/plant.hpp"
#include "hil/plant/plant_ports.hpp"
#include "hil/plant/quadrature_encoder.hpp"
#include "hil/plant/rwp_config.hpp"  // load_rwp_params, for convenience
#include "hil/plant/rwp_params.hpp"

namespace hil::plant {

// The pendulum's constants: parameters, derived constants and the parts' models. Immutable once
// built, so that several plants can share one (shared_ptr<const RwpModel>).
struct RwpModel {
  // Throws std::invalid_argument if a parameter is out of range (validate_rwp_params).
  explicit RwpModel(const RwpParams& params);

  RwpParams params;
  double gravity_torque_scale_Nm;  // M g d
  DcMotor motor;
  bool backlash;
  std::size_t state_size;
  HBridgeModel hbridge;
  QuadratureEncoder pendulum_encoder;
  QuadratureEncoder motor_encoder;
  double contact_omega_rad_s;  // sqrt(k (1/J_m + 1/J_w)), backlash only
  PortTables<2, 1> ports;      // the declared sensor and actuator ports (plant_ports.hpp)
};

// The pendulum's mutable part, all that a snapshot holds (the encoders have no state of their own:
// they read the angles).
struct RwpData {
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();  // first state_size: state
  double time_s = 0.0;
  double time_compensation_s = 0.0;  // Kahan summation keeps time exact-ish over long runs
  HBridgeState hbridge;
  // A scenario's external torque on the pendulum body about the pivot; positive towards +theta
  // (the side gravity's torque M g d sin(theta) is positive on).
  double disturbance_torque_Nm = 0.0;
  // The parameters a scenario may change (parameters()); the preset's after reset().
  double pivot_friction_Nms = 0.0;
  double payload_kg = 0.0;  // a point mass at the centre of mass (com_distance_m)
};

class ReactionWheelPendulum final : public Plant {
 public:
  static constexpr std::size_t kStateSize = 4;  // rigid gearbox (no backlash)
  static constexpr std::size_t kBacklashStateSize = 6;
  // State indices: x = [theta_rad, theta_dot_rad_s, wheel_angle_rad, wheel_speed_rad_s]; the wheel
  // angle and speed are absolute (relative to the ground). With backlash two more follow: the
  // gearbox output's angle and speed relative to the pendulum body.
  static constexpr std::size_t kTheta = 0, kThetaDot = 1, kWheelAngle = 2, kWheelSpeed = 3;
  static constexpr std::size_t kMotorSideAngle = 4, kMotorSideSpeed = 5;
  using BacklashState = Eigen::Matrix<double, 6, 1>;
  // Sensor channels.
  static constexpr std::size_t kPendulumEncoder = 0;  // theta, 0 counts at upright
  static constexpr std::size_t kMotorEncoder = 1;  // motor shaft vs body: n (wheel_angle - theta)

  // Throws std::invalid_argument if a parameter is out of range (validate_rwp_params).
  explicit ReactionWheelPendulum(const RwpParams& params = RwpParams{});

  std::string_view name() const noexcept override { return "rwp"; }
  std::span<const std::string_view> state_names() const noexcept override;
  std::size_t actuator_count() const noexcept override { return 1; }
  std::size_t sensor_count() const noexcept override { return 2; }
  std::span<const link::PortDescriptor> sensor_ports() const noexcept override {
    return model_->ports.sensors;
  }
  std::span<const link::PortDescriptor> actuator_ports() const noexcept override {
    return model_->ports.actuators;
  }
  // RT-safe. duty[0] -> H-bridge.
  void set_actuators(std::span<const double> duty) noexcept override;
  std::span<const std::string_view> disturbance_names() const noexcept override;
  void set_disturbances(std::span<const double> loads) noexcept override;
  // supply_V (the bridge's), pivot_friction_Nms, payload_kg (a point mass taken on at the centre
  // of mass: M g d and J_p grow by payload g d and payload d^2).
  std::span<const ParameterPort> parameters() const noexcept override;
  void set_parameters(std::span<const double> values) noexcept override;
  // RT-safe, allocation-free. Classic RK4 with the H-bridge voltage held over the step.
  void step(double dt_s) noexcept override;
  // RT-safe. counts[0] = pendulum encoder, counts[1] = motor-shaft encoder.
  void read_sensors(std::span<int32_t> counts) const noexcept override;
  std::span<const double> state() const noexcept override {
    return {data_.x.data(), model_->state_size};
  }
  double time_s() const noexcept override { return data_.time_s; }
  // RT-safe. theta wrapped to [-pi, pi) (state()[0] keeps the unwrapped angle): the angle from
  // upright the report judges.
  double theta_wrapped_rad() const noexcept;
  // Accepts state_names().size() entries; with backlash also 4 (the gearbox output then starts
  // engaged at the centre of the play, moving with the wheel).
  void reset(std::span<const double> x0) override;
  double nominal_step_s() const noexcept override { return 1.0 / model_->params.rate_hz; }
  std::size_t input_count() const noexcept override { return 1; }
  bool evaluate_derivative(std::span<const double> x, std::span<const double> duty,
                           std::span<double> dx) const noexcept override;
  double energy_J() const noexcept override { return total_energy_J(); }
  bool has_backlash() const noexcept { return model_->backlash; }

  // RT-safe. dx/dt of the rigid model at state x with motor terminal voltage voltage_V (ignored
  // when open_circuit).
  Eigen::Vector4d derivative(const Eigen::Vector4d& x, double voltage_V,
                             bool open_circuit) const noexcept;
  // RT-safe. dx/dt of the model with backlash (6 states).
  BacklashState derivative_with_backlash(const BacklashState& x, double voltage_V,
                                         bool open_circuit) const noexcept;

  // Observables of the current state (RT-safe).
  // 1/2 J_p th_d^2 + 1/2 J_w w_w^2 + M g d cos th (+ 1/2 J_m (w_s + th_d)^2 + contact energy)
  double total_energy_J() const noexcept;
  // About the pivot: J_p th_d + J_w w_w (+ J_m (w_s + th_d) with backlash).
  double angular_momentum_Nms() const noexcept;
  double gravity_torque_Nm() const noexcept;           // M g d sin th
  double motor_current_A() const noexcept;             // armature current at the present voltage
  double motor_torque_Nm() const noexcept;             // tau, on the wheel (and -tau on the body)
  double wheel_speed_relative_rad_s() const noexcept;  // omega_w - theta_d (what the motor sees)
  double motor_voltage_V() const noexcept { return data_.hbridge.voltage_V(); }

  const RwpParams& params() const noexcept { return model_->params; }
  const HBridgeState& h_bridge() const noexcept { return data_.hbridge; }
  const QuadratureEncoder& pendulum_encoder() const noexcept { return model_->pendulum_encoder; }
  const QuadratureEncoder& motor_encoder() const noexcept { return model_->motor_encoder; }

  // Model / data split (snapshot and replay). A plant on a shared model; throws
  // std::invalid_argument if model is null.
  explicit ReactionWheelPendulum(std::shared_ptr<const RwpModel> model);
  const std::shared_ptr<const RwpModel>& model() const noexcept { return model_; }
  // Setup-time: the data a new plant of this model starts with (storage for save()).
  RwpData make_data() const;
  // RT-safe, allocation-free: copy the mutable data out / back in (the state, time, H-bridge).
  void save(RwpData& out) const noexcept { out = data_; }
  void restore(const RwpData& in) noexcept { data_ = in; }
  std::unique_ptr<PlantSnapshot> make_snapshot() const override;
  bool save_snapshot(PlantSnapshot& snapshot) const noexcept override;
  bool restore_snapshot(const PlantSnapshot& snapshot) noexcept override;

 private:
  // Speed the motor's back-emf and friction act on (wheel side of the gearbox).
  inline double motor_speed_rad_s(double theta_dot, double wheel_speed) const noexcept;
  inline double current_A(double voltage_V, bool open_circuit, double motor_speed) const noexcept;
  // M g d and J_p with the present payload.
  double gravity_torque_Nm_per_sin() const noexcept {
    return model_->gravity_torque_scale_Nm +
           data_.payload_kg * model_->params.gravity_m_s2 * model_->params.com_distance_m;
  }
  double pendulum_inertia_kgm2() const noexcept {
    const double d = model_->params.com_distance_m;
    return model_->params.pendulum_inertia_kgm2 + data_.payload_kg * d * d;
  }
  // derivative() itself; inline (defined in the .cpp) so that the four RK4 stages of step() inline
  // it instead of calling out of line. Private, so no other translation unit uses it.
  inline Eigen::Vector4d rigid_derivative(const Eigen::Vector4d& x, double voltage_V,
                                          bool open_circuit) const noexcept;
  BacklashState rk4_with_backlash(const BacklashState& x, double dt_s, double voltage_V,
                                  bool open_circuit) const noexcept;
  int contact_side(const BacklashState& x) const noexcept;  // -1, 0 (in the play), +1
  void step_with_backlash(double dt_s, double voltage_V, bool open_circuit) noexcept;

  std::shared_ptr<const RwpModel> model_;
  RwpData data_;
};

}  // namespace hil::plant
