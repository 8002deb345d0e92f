#pragma once
// Reference controller for the reaction-wheel pendulum (seed 000): state estimation from the two
// encoders and the paper's discrete LQR at 200 Hz.
//
// Portable on purpose: no Linux, no heap, no exceptions, no I/O. This is the code that would run on
// the microcontroller; firmware/linux/ only connects it to a serial link.
#include <array>
#include <cstdint>

#include "hil/fw/controller.hpp"

namespace hil::fw {

struct RwpControllerConfig {
  int32_t pendulum_counts_per_rev = 8192;  // counts 0 = upright (see docs/protocol.md)
  int32_t motor_counts_per_rev = 2048;     // motor shaft, relative to the pendulum body
  double gear_ratio = 14.0;                // motor turns per wheel turn
  double control_period_s = 0.005;         // T_s of the discrete design (200 Hz)
  // u = -K x with x = [theta_rad, theta_dot_rad_s, wheel_speed_rad_s]; seed 000 eq. 14.
  std::array<double, 3> gain_K{-55.4067, -8.5226, -0.5919};
  double max_duty = 1.0;
  // Cut-off of the first-order filter on the differentiated encoder angles; the encoders are the
  // only sensors, and an unfiltered difference of a 8192-count encoder at 200 Hz has 0.15 rad/s
  // steps.
  double velocity_filter_hz = 40.0;
  // true: the wheel speed in the state is absolute (motor encoder speed / n + theta_dot), as the
  // paper's model assumes; false: the relative speed the motor encoder measures.
  bool wheel_speed_absolute = true;

  // The MCU build's generated configuration is checked against the registry's with it.
  bool operator==(const RwpControllerConfig&) const = default;
};

struct RwpEstimate {
  double theta_rad = 0;
  double theta_dot_rad_s = 0;
  double wheel_speed_rad_s = 0;
};

// Sensor ports 0 and 1 (pendulum and motor-shaft encoder counts); one duty.
class RwpLqrController final : public SingleDutyController {
 public:
  explicit RwpLqrController(const RwpControllerConfig& config) noexcept;

  // Controller
  std::string_view name() const noexcept override { return "RwpLqrController"; }
  double control_period_s() const noexcept override { return cfg_.control_period_s; }
  void on_sensor(uint32_t seq, std::span<const int32_t> codes) noexcept override {
    if (codes.size() >= 2) on_sensor(seq, codes[0], codes[1]);
  }

  // Latest encoder counts from a sensor frame (any rate; the newest wins).
  void on_sensor(uint32_t sensor_seq, int32_t pendulum_counts, int32_t motor_counts) noexcept;

  // One control period: estimate the state from the newest counts and return the saturated duty.
  double update() noexcept override;

  const RwpEstimate& estimate() const noexcept { return est_; }
  double tilt_rad() const noexcept override { return est_.theta_rad; }
  void reset() noexcept override;

  // What it was built with (the MCU build generates its configuration from it).
  const RwpControllerConfig& config() const noexcept { return cfg_; }

 private:
  RwpControllerConfig cfg_;
  double alpha_;  // filter coefficient per control period
  bool has_previous_ = false;
  int32_t pend_ = 0, motor_ = 0, prev_pend_ = 0, prev_motor_ = 0;
  RwpEstimate est_;
  double wheel_rel_rad_s_ = 0;
};

// Count difference across int32 wrap-around (encoders report wrapping counts).
inline int32_t count_delta(int32_t now, int32_t before) noexcept {
  return static_cast<int32_t>(static_cast<uint32_t>(now) - static_cast<uint32_t>(before));
}

}  // namespace hil::fw
