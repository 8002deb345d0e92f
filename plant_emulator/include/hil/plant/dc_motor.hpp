#pragma once
// Permanent-magnet DC motor with an ideal gearbox, referred to the gearbox output shaft:
//
//   L di/dt = V - R i - K_e n w          (L = 0: i = (V - K_e n w) / R, the current follows at
//   once) tau_out = n K_t i - B w - T_c sat(w)  torque on the load, w = output speed relative to
//   the stator
//
// n is motor-shaft turns per output turn. Friction is referred to the output shaft: B viscous,
// T_c Coulomb (smoothed by tanh(w / w_s) so that the right-hand side stays continuous for RK4).
// Every imperfection defaults to ideal (no inductance, no friction).
#include <cmath>

namespace hil::plant {

struct DcMotorParams {
  double resistance_ohm = 1.0;            // R, (0, 1e4]
  double inductance_H = 0.0;              // L, [0, 10]; 0 = neglected
  double torque_constant_Nm_A = 0.01;     // K_t at the motor shaft, [0, 10]
  double back_emf_V_s = 0.01;             // K_e at the motor shaft, V/(rad/s), [0, 10]
  double gear_ratio = 1.0;                // n, (0, 1000]
  double viscous_friction_Nms = 0.0;      // B at the output shaft, [0, 100]
  double coulomb_friction_Nm = 0.0;       // T_c at the output shaft, [0, 100]
  double coulomb_smoothing_rad_s = 1e-3;  // w_s, (0, 10]
};

class DcMotor {
 public:
  // Throws std::invalid_argument naming the field and the allowed range.
  explicit DcMotor(const DcMotorParams& params = DcMotorParams{});

  // The RT-safe calls below run several times per RK4 step of every plant: defined here so that
  // they inline into the plants' derivatives.

  // RT-safe. Quasi-static current (L neglected); 0 when the terminals are open.
  double current_A(double voltage_V, double output_speed_rad_s, bool open_circuit) const noexcept {
    if (open_circuit) return 0.0;
    return (voltage_V - emf_per_output_speed_ * output_speed_rad_s) * inverse_resistance_;
  }
  // RT-safe. di/dt for L > 0 (0 if L == 0).
  double current_rate_A_s(double voltage_V, double current_A,
                          double output_speed_rad_s) const noexcept {
    return (voltage_V - params_.resistance_ohm * current_A -
            emf_per_output_speed_ * output_speed_rad_s) *
           inverse_inductance_;
  }
  // RT-safe. Torque on the load at the output shaft.
  double output_torque_Nm(double current_A, double output_speed_rad_s) const noexcept {
    return torque_per_current_ * current_A - friction_torque_Nm(output_speed_rad_s);
  }
  // RT-safe. Friction torque alone (what output_torque_Nm subtracts), for energy bookkeeping.
  double friction_torque_Nm(double output_speed_rad_s) const noexcept {
    double friction = params_.viscous_friction_Nms * output_speed_rad_s;
    // Skipped when ideal so that the default costs no tanh.
    if (params_.coulomb_friction_Nm > 0.0) {
      friction += params_.coulomb_friction_Nm * std::tanh(output_speed_rad_s * inverse_smoothing_);
    }
    return friction;
  }

  bool has_inductance() const noexcept { return params_.inductance_H > 0.0; }
  const DcMotorParams& params() const noexcept { return params_; }

 private:
  DcMotorParams params_;
  double emf_per_output_speed_;  // n K_e
  double torque_per_current_;    // n K_t
  double inverse_resistance_;
  double inverse_inductance_;
  double inverse_smoothing_;
};

}  // namespace hil::plant
