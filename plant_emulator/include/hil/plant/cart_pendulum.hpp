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

class CartPendulum final : public Plant {
 public:
  // State: [x_m, x_dot_m_s, theta_rad, theta_dot_rad_s] (+ motor_current_A with a DC-motor drive
  // whose inductance is > 0).
  static constexpr std::size_t kX = 0, kXDot = 1, kTheta = 2, kThetaDot = 3, kCurrent = 4;
  static constexpr std::size_t kMaxStateSize = 5;
  static constexpr std::size_t kPositionAdc = 0, kAngleAdc = 1;  // sensor channels
  using State = Eigen::Matrix<double, 5, 1>;

  // Throws std::invalid_argument if a parameter is out of range (validate_cart_pendulum_params).
  explicit CartPendulum(const CartPendulumParams& params = CartPendulumParams{});

  std::string_view name() const noexcept override { return "cart_pendulum"; }
  std::span<const std::string_view> state_names() const noexcept override;
  std::span<const link::PortDescriptor> sensor_ports() const noexcept override {
    return ports_.sensors;
  }
  std::span<const link::PortDescriptor> actuator_ports() const noexcept override {
    return ports_.actuators;
  }
  std::size_t actuator_count() const noexcept override { return 1; }
  std::size_t sensor_count() const noexcept override { return 2; }
  // RT-safe. Servo: duty[0] is the position reference in [-1, 1]; DC motor: the H-bridge duty.
  void set_actuators(std::span<const double> duty) noexcept override;
  // RT-safe, allocation-free. RK4 with impacts located inside the step; converts the sensors.
  void step(double dt_s) noexcept override;
  // RT-safe. ADC codes of the x and theta potentiometers (converted at the end of the last step).
  void read_sensors(std::span<int32_t> counts) const noexcept override;
  std::span<const double> state() const noexcept override { return {x_.data(), state_size_}; }
  double time_s() const noexcept override { return time_s_; }
  // Throws std::invalid_argument unless x0 has state_names().size() finite entries inside the
  // stops (|x| <= travel, |theta| <= angle limit).
  void reset(std::span<const double> x0) override;
  double nominal_step_s() const noexcept override { return 1.0 / params_.rate_hz; }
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
  int cart_held() const noexcept { return cart_held_; }
  int pendulum_held() const noexcept { return pendulum_held_; }
  std::uint64_t impact_count() const noexcept { return impacts_; }
  const CartPendulumParams& params() const noexcept { return params_; }
  const PotentiometerAdc& position_adc() const noexcept { return position_adc_; }
  const PotentiometerAdc& angle_adc() const noexcept { return angle_adc_; }

 private:
  State rk4(const State& x, double dt_s) const noexcept;
  double drive_input() const noexcept;
  void update_holds() noexcept;
  void impact_cart(double side) noexcept;
  void impact_pendulum(double side) noexcept;
  void convert_sensors() noexcept;

  CartPendulumParams params_;
  double m_, d_, jo_, mgd_;  // pendulum mass, pivot to CoM, inertia about pivot, m g d
  DcMotor motor_;
  bool motor_drive_;
  bool current_state_;
  std::size_t state_size_;
  HBridge hbridge_;
  double servo_reference_ = 0.0;  // sat(u), servo drive
  PotentiometerAdc position_adc_;
  PotentiometerAdc angle_adc_;
  std::array<std::int32_t, 2> sensors_{};
  State x_;
  int cart_held_ = 0;
  int pendulum_held_ = 0;
  std::uint64_t impacts_ = 0;
  double time_s_ = 0.0;
  double time_compensation_s_ = 0.0;
  PortTables<2, 1> ports_;
};

}  // namespace hil::plant
