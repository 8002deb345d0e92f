#pragma once
// Bytronics PCS cart-pendulum of seed paper 001 (docs/models.md): an inverted pendulum with a tip
// mass on a cart that a toothed belt moves along a rail, end stops at +-30 deg, travel +-0.25 m,
// potentiometers for x and theta read as ADC codes.
//
// Lagrange, q = [x, theta], theta = 0 upright, positive towards +x; m pendulum mass, d pivot to its
// centre of mass, J_o its inertia about the pivot:
//   (M + m) x_dd + m d cos(th) th_dd = F - b_x x_d + m d sin(th) th_d^2
//   m d cos(th) x_dd + J_o th_dd     = m g d sin(th) - b_th th_d
// Servo drive: x_dd = (x_ref - x - a1 x_d) / a2 replaces the first row (the loop is stiff; the
// pendulum cannot push the cart). DC-motor drive: F = tau_out / r_pulley, motor speed x_d / r.
// Stops: an impact is located inside the step (regula falsi on the RK4 step) and reverses the
// velocity into the stop times e, through an impulse the stop applies (internal for the pendulum
// stops, which sit on the cart; external for the rail's stops).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "hil/plant/cart_pendulum_params.hpp"
#include "hil/plant/dc_motor.hpp"
#include "hil/plant/h_bridge.hpp"
#include "hil/plant/plant.hpp"
#include "hil/plant/plant_ports.hpp"
#include "hil/plant/potentiometer_adc.hpp"

namespace hil::plant {

// The cart-pendulum's constants: parameters, derived constants and the parts' models. Immutable
// once built, so that several plants can share one (shared_ptr<const CartPendulumModel>).
struct CartPendulumModel {
  // Throws std::invalid_argument if a parameter is out of range (validate_cart_pendulum_params).
  explicit CartPendulumModel(const CartPendulumParams& params);

  CartPendulumParams params;
  double m, d, jo, mgd;  // pendulum mass, pivot to CoM, inertia about pivot, m g d
  DcMotor motor;
  bool motor_drive;
  bool current_state;
  std::size_t state_size;
  HBridgeModel hbridge;
  PotentiometerAdcModel position_adc;
  PotentiometerAdcModel angle_adc;
  double cart_switch_at_m, pendulum_switch_at_rad;  // |x|, |theta| at which a limit switch closes
  PortTables<3, 1> ports;  // the declared sensor and actuator ports (plant_ports.hpp)
};

// The cart-pendulum's mutable part, all that a snapshot holds.
struct CartPendulumData {
  Eigen::Matrix<double, 5, 1> x = Eigen::Matrix<double, 5, 1>::Zero();
  HBridgeState hbridge;
  double servo_reference = 0.0;  // sat(u), servo drive
  // A scenario's external loads: a horizontal force on the cart (positive towards +x; motor
  // drive only: the servo drive is a position loop the model has no force input for) and a
  // torque on the pendulum about its pivot (positive towards +theta).
  double disturbance_force_N = 0.0;
  double disturbance_torque_Nm = 0.0;
  // The parameters a scenario may change (parameters()); the preset's after reset().
  double pivot_friction_Nms = 0.0;
  double cart_friction_Ns_m = 0.0;
  GaussianNoise position_noise;  // the ADCs' noise generators
  GaussianNoise angle_noise;
  std::array<std::int32_t, 3> sensors{};  // converted at the end of the last step
  std::uint32_t switches_touched = 0;     // limit switches an impact closed during this step
  int cart_held = 0;
  int pendulum_held = 0;
  std::uint64_t impacts = 0;
  double time_s = 0.0;
  double time_compensation_s = 0.0;
};

class CartPendulum final : public Plant {
 public:
  // State: [x_m, x_dot_m_s, theta_rad, theta_dot_rad_s] (+ motor_current_A with a DC-motor drive
  // whose inductance is > 0).
  static constexpr std::size_t kX = 0, kXDot = 1, kTheta = 2, kThetaDot = 3, kCurrent = 4;
  static constexpr std::size_t kMaxStateSize = 5;
  // Sensor channels: the potentiometers' ADC codes and the limit switches' bit field.
  static constexpr std::size_t kPositionAdc = 0, kAngleAdc = 1, kEndStopSwitches = 2;
  static constexpr std::size_t kSensorCount = 3;
  // Bits of kEndStopSwitches: the cart at the -x / +x end of the rail, the pendulum on its
  // -theta / +theta stop.
  static constexpr std::uint32_t kCartNegativeStop = 1u << 0, kCartPositiveStop = 1u << 1,
                                 kPendulumNegativeStop = 1u << 2, kPendulumPositiveStop = 1u << 3;
  using State = Eigen::Matrix<double, 5, 1>;

  // Throws std::invalid_argument if a parameter is out of range (validate_cart_pendulum_params).
  explicit CartPendulum(const CartPendulumParams& params = CartPendulumParams{});

  std::string_view name() const noexcept override { return "cart_pendulum"; }
  std::span<const std::string_view> state_names() const noexcept override;
  std::span<const link::PortDescriptor> sensor_ports() const noexcept override {
    return model_->ports.sensors;
  }
  std::span<const link::PortDescriptor> actuator_ports() const noexcept override {
    return model_->ports.actuators;
  }
  std::size_t actuator_count() const noexcept override { return 1; }
  std::size_t sensor_count() const noexcept override { return kSensorCount; }
  // RT-safe. Servo: duty[0] is the position reference in [-1, 1]; DC motor: the H-bridge duty.
  void set_actuators(std::span<const double> duty) noexcept override;
  // Motor drive: cart_force_N, pendulum_torque_Nm; servo drive: pendulum_torque_Nm.
  std::span<const std::string_view> disturbance_names() const noexcept override;
  void set_disturbances(std::span<const double> loads) noexcept override;
  // pivot_friction_Nms; with the motor drive also supply_V (the bridge's) and cart_friction_Ns_m.
  std::span<const ParameterPort> parameters() const noexcept override;
  void set_parameters(std::span<const double> values) noexcept override;
  // RT-safe, allocation-free. RK4 with impacts located inside the step; converts the sensors.
  void step(double dt_s) noexcept override;
  // RT-safe. ADC codes of the x and theta potentiometers (converted at the end of the last step).
  void read_sensors(std::span<int32_t> counts) const noexcept override;
  std::span<const double> state() const noexcept override {
    return {data_.x.data(), model_->state_size};
  }
  double time_s() const noexcept override { return data_.time_s; }
  // Throws std::invalid_argument unless x0 has state_names().size() finite entries inside the
  // stops (|x| <= travel, |theta| <= angle limit).
  void reset(std::span<const double> x0) override;
  double nominal_step_s() const noexcept override { return 1.0 / model_->params.rate_hz; }
  std::size_t input_count() const noexcept override { return 1; }
  // The free dynamics (no stop active).
  bool evaluate_derivative(std::span<const double> x, std::span<const double> duty,
                           std::span<double> dx) const noexcept override;
  double energy_J() const noexcept override { return total_energy_J(); }

  // RT-safe. dx/dt with the drive input (x_ref in m for the servo, terminal voltage for the
  // motor) and the stops that hold a body (-1, 0, +1: at the negative stop, free, positive stop).
  State derivative(const State& x, double drive_input, bool open_circuit, int cart_held,
                   int pendulum_held) const noexcept;

  // Observables (RT-safe).
  double total_energy_J() const noexcept;  // cart + pendulum kinetic + potential (+ L i^2/2)
  double horizontal_momentum_Ns() const noexcept;  // (M + m) x_d + m d cos(th) th_d
  double tip_position_m() const noexcept;          // y = x + L sin(theta), the paper's output
  int cart_held() const noexcept { return data_.cart_held; }
  int pendulum_held() const noexcept { return data_.pendulum_held; }
  std::uint64_t impact_count() const noexcept { return data_.impacts; }
  const CartPendulumParams& params() const noexcept { return model_->params; }
  const PotentiometerAdcModel& position_adc() const noexcept { return model_->position_adc; }
  const PotentiometerAdcModel& angle_adc() const noexcept { return model_->angle_adc; }

  // Model / data split (snapshot and replay). A plant on a shared model; throws
  // std::invalid_argument if model is null or its initial state is outside the stops.
  explicit CartPendulum(std::shared_ptr<const CartPendulumModel> model);
  const std::shared_ptr<const CartPendulumModel>& model() const noexcept { return model_; }
  // Setup-time: the data a new plant of this model starts with (storage for save()).
  CartPendulumData make_data() const;
  // RT-safe, allocation-free: copy the mutable data out / back in (state, time, holds, H-bridge,
  // servo reference, ADC codes and noise generators).
  void save(CartPendulumData& out) const noexcept { out = data_; }
  void restore(const CartPendulumData& in) noexcept { data_ = in; }
  std::unique_ptr<PlantSnapshot> make_snapshot() const override;
  bool save_snapshot(PlantSnapshot& snapshot) const noexcept override;
  bool restore_snapshot(const PlantSnapshot& snapshot) noexcept override;

 private:
  State rk4(const State& x, double dt_s) const noexcept;
  double drive_input() const noexcept;
  void update_holds() noexcept;
  void impact_cart(double side) noexcept;
  void impact_pendulum(double side) noexcept;
  void convert_sensors() noexcept;

  std::shared_ptr<const CartPendulumModel> model_;
  CartPendulumData data_;
};

}  // namespace hil::plant
