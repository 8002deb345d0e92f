#pragma once
// Reference controller for the Bytronics cart-pendulum (seed 001): reads the x and theta
// potentiometers as ADC codes, estimates the velocities by filtered differences, and applies a
// discrete state feedback u = -K [x, x_dot, theta, theta_dot] designed by LQR on the linearised
// servo-driven model (hil-model lqr, docs/models.md). u is the servo reference in [-1, 1].
//
// Portable: no Linux, no heap, no exceptions, no I/O.
#include <array>
#include <cstdint>

#include "hil/fw/controller.hpp"

namespace hil::fw {

struct CartPendulumControllerConfig {
  int32_t adc_max_code = 4095;       // 12-bit converters
  double position_at_zero_m = -0.3;  // potentiometer calibration: code 0 ...
  double position_at_full_m = 0.3;   // ... and full code
  double angle_at_zero_rad = -0.6;
  double angle_at_full_rad = 0.6;
  double control_period_s = 0.01;  // 100 Hz, the paper's sample rate
  // hil-model lqr --plant cart_pendulum --preset config/plants/cart_pendulum.toml --ts 0.01
  //   --q 100,1,100,1 --r 1  (servo drive, 100 Hz; u = -K x)
  std::array<double, 4> gain_K{-4.4268, -0.367085, -0.75743, -0.112118};
  double velocity_filter_hz = 20.0;
  double max_output = 1.0;

  // The MCU build's generated configuration is checked against the registry's with it.
  bool operator==(const CartPendulumControllerConfig&) const = default;
};

struct CartPendulumEstimate {
  double x_m = 0, x_dot_m_s = 0, theta_rad = 0, theta_dot_rad_s = 0;
};

// Sensor ports 0 and 1 (x and theta ADC codes); one output (the servo reference or duty).
class CartPendulumController final : public SingleDutyController {
 public:
  explicit CartPendulumController(const CartPendulumControllerConfig& config) noexcept;
  void on_sensor(int32_t position_code, int32_t angle_code) noexcept;

  // Controller
  std::string_view name() const noexcept override { return "CartPendulumController"; }
  double control_period_s() const noexcept override { return cfg_.control_period_s; }
  void on_sensor(uint32_t seq, std::span<const int32_t> codes) noexcept override {
    if (codes.size() < 2) return;
    seq_ = seq;
    on_sensor(codes[0], codes[1]);
  }

  // One control period: the saturated servo reference.
  double update() noexcept override;
  const CartPendulumEstimate& estimate() const noexcept { return est_; }
  double tilt_rad() const noexcept override { return est_.theta_rad; }
  void reset() noexcept override;

  // What it was built with (the MCU build generates its configuration from it).
  const CartPendulumControllerConfig& config() const noexcept { return cfg_; }

 private:
  CartPendulumControllerConfig cfg_;
  double alpha_;
  bool has_previous_ = false;
  int32_t position_code_ = 0, angle_code_ = 0;
  double prev_x_ = 0, prev_theta_ = 0;
  CartPendulumEstimate est_;
};

}  // namespace hil::fw
