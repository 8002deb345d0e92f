#pragma once
// Backlash (dead band) between two shafts, as a contact that transmits no torque inside the gap
// and a stiff spring-damper once the teeth touch:
//
//   delta = angle_driving - angle_driven, h = dead_band_rad / 2
//   tau = 0                                        |delta| <= h
//   tau = k (delta - h sgn(delta)) + c d(delta)/dt  otherwise (torque on the driven shaft)
//
// dead_band_rad = 0 means no backlash: plants then couple the shafts rigidly and never call this.
#include <cmath>

namespace hil::plant {

struct BacklashParams {
  double dead_band_rad = 0.0;              // total play, [0, 1]
  double contact_stiffness_Nm_rad = 1000;  // k, (0, 1e7]
  double contact_damping_Nms = 0.0;        // c, [0, 1e3]
};

// RT-safe. Torque the driving shaft applies to the driven one.
inline double backlash_torque_Nm(const BacklashParams& p, double deflection_rad,
                                 double deflection_rate_rad_s) noexcept {
  const double half = 0.5 * p.dead_band_rad;
  if (std::abs(deflection_rad) <= half) return 0.0;
  const double penetration = deflection_rad - std::copysign(half, deflection_rad);
  return p.contact_stiffness_Nm_rad * penetration + p.contact_damping_Nms * deflection_rate_rad_s;
}

// RT-safe. Elastic energy stored in the contact.
inline double backlash_energy_J(const BacklashParams& p, double deflection_rad) noexcept {
  const double half = 0.5 * p.dead_band_rad;
  if (std::abs(deflection_rad) <= half) return 0.0;
  const double penetration = std::abs(deflection_rad) - half;
  return 0.5 * p.contact_stiffness_Nm_rad * penetration * penetration;
}

}  // namespace hil::plant
