#include "hil/plant/rwp_linear_model.hpp"

namespace hil::plant {

RwpLinearModel rwp_linear_model(const RwpParams& p) noexcept {
  // d tau / d omega_m = -(n^2 K_t K_v / R_a + B_motor): electrical plus mechanical damping.
  const double damping_Nms = p.gear_ratio * p.gear_ratio * p.torque_constant_Nm_A * p.back_emf_V_s /
                                 p.armature_resistance_ohm +
                             p.motor_friction_Nms;
  const double torque_per_duty_Nm =
      p.gear_ratio * p.torque_constant_Nm_A * p.hbridge.supply_V / p.armature_resistance_ohm;
  const double jp = p.pendulum_inertia_kgm2;
  const double jw = p.wheel_inertia_kgm2;
  // With the relative speed omega_m = omega_w - theta_d, the same damping also couples theta_d.
  const double theta_dot_coupling = p.motor_speed_relative ? damping_Nms : 0.0;

  RwpLinearModel m;
  m.A << 0.0, 1.0, 0.0,  //
      p.total_mass_kg() * p.gravity_m_s2 * p.com_distance_m / jp,
      -(p.pivot_friction_Nms + theta_dot_coupling) / jp, damping_Nms / jp,  //
      0.0, theta_dot_coupling / jw, -damping_Nms / jw;
  m.B << 0.0, -torque_per_duty_Nm / jp, torque_per_duty_Nm / jw;
  return m;
}

RwpLinearModel rwp_published_linear_model() noexcept {
  RwpLinearModel m;
  m.A << 0.0, 1.0, 0.0,          //
      41.5995, -0.0792, 7.1793,  //
      0.0, 0.0, -66.8094;
  m.B << 0.0, -47.3114, 440.2752;
  return m;
}

}  // namespace hil::plant
