#pragma once
// Parameters of the reaction-wheel pendulum (seed paper 000). SI units throughout; the defaults are
// the paper's Tables 1-2. Ranges are checked by validate_rwp_params (rwp_config.hpp).
#include <array>

#include "hil/plant/backlash.hpp"
#include "hil/plant/h_bridge.hpp"
#include "hil/plant/quadrature_encoder.hpp"

namespace hil::plant {

struct RwpParams {
  double pendulum_mass_kg = 0.07679;        // M_p
  double motor_mass_kg = 0.160;             // M_m (the motor sits on the pendulum)
  double wheel_mass_kg = 0.135;             // M_w
  double pendulum_inertia_kgm2 = 15.15e-3;  // J_p, whole moving body about the pivot
  double wheel_inertia_kgm2 = 16.28e-4;     // J_w, wheel about its own axis
  double pivot_friction_Nms = 0.0012;       // B_p, viscous, pivot to ground
  double motor_friction_Nms = 0.0646;       // B_motor, viscous, referred to the wheel side
  double com_distance_m = 0.17262;          // d, pivot to the centre of mass of M
  double gravity_m_s2 = 9.82;
  double armature_resistance_ohm = 21.0;  // R_a
  double back_emf_V_s = 0.0449;           // K_v, V/(rad/s) at the motor shaft
  double torque_constant_Nm_A = 0.04479;  // K_t at the motor shaft
  double gear_ratio = 14;                 // n, motor shaft turns per wheel turn
  // true: back-emf and motor friction act on the wheel speed relative to the pendulum body (the
  // physical model; the motor is mounted on the body). false: the paper's simplification, which
  // uses the absolute wheel speed.
  bool motor_speed_relative = true;
  // Backlash between the gearbox output and the wheel (the paper blames it for its 4 deg
  // oscillation). Off by default (dead_band_rad = 0: rigid). When on, the gearbox output becomes a
  // body of its own with the rotor inertia reflected through the gear (n^2 J_rotor), which then
  // must be > 0, and the state grows by its angle and speed.
  BacklashParams backlash;
  double motor_side_inertia_kgm2 = 0.0;  // J_m, wheel side of the gearbox, [0, 100]
  HBridgeParams hbridge;
  EncoderParams pendulum_encoder{8192};
  EncoderParams motor_encoder{2048};
  double rate_hz = 10000;  // RK4 step rate the configuration asks for
  // [theta_rad, theta_dot_rad_s, wheel_angle_rad, wheel_speed_rad_s]
  std::array<double, 4> initial_state{};

  double total_mass_kg() const noexcept { return pendulum_mass_kg + motor_mass_kg + wheel_mass_kg; }
};

}  // namespace hil::plant
