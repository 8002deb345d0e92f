#pragma once
// Swing-up for the reaction-wheel pendulum (seed 000): from hanging, pump energy with the wheel,
// then hand over to the published LQR near upright.
//
// Pumping: every reversal of the motor voltage spins the wheel from one no-load speed to the other
// within ~20 ms (J_w / c), and its reaction is a torque impulse on the pendulum. The impulse does
// most work where the pendulum is fastest, at the bottom, so the voltage switches as the pendulum
// passes the bottom, in the sense that pushes it on:
//   duty = -sign(phi) min(1, pump_gain (E_top - E) / (2 M g d)),   phi = theta - pi wrapped
// with E = J_p theta_dot^2 / 2 + M g d (cos theta - 1) (0 upright at rest, -2 M g d hanging). The
// energy factor makes the last swings gentle, so the pendulum arrives near upright slowly enough
// for the LQR, which takes over inside catch_angle_rad and hands back outside release_angle_rad.
// docs/models.md "Swing-up" has the design and the figures.
//
// Portable: no heap, no exceptions.
#include "hil/fw/controller.hpp"
#include "hil/fw/rwp_lqr_controller.hpp"

namespace hil::fw {

struct RwpSwingUpConfig {
  RwpControllerConfig lqr;                        // the estimator and the catching controller
  double pendulum_inertia_kgm2 = 15.15e-3;        // J_p (seed 000 Table 1)
  double gravity_torque_Nm = 0.630232;            // M g d
  double pump_gain = 6.0;                         // duty per (energy missing / 2 M g d)
  double catch_angle_rad = 0.3490658503988659;    // 20 deg: the LQR takes over inside
  double release_angle_rad = 0.5235987755982988;  // 30 deg: and hands back outside

  // The MCU build's generated configuration is checked against the registry's with it.
  bool operator==(const RwpSwingUpConfig&) const = default;
};

class RwpSwingUpController final : public SingleDutyController {
 public:
  explicit RwpSwingUpController(const RwpSwingUpConfig& config) noexcept
      : cfg_(config), lqr_(config.lqr) {}

  std::string_view name() const noexcept override { return "RwpSwingUpController"; }
  double control_period_s() const noexcept override { return lqr_.control_period_s(); }
  void on_sensor(uint32_t seq, std::span<const int32_t> codes) noexcept override;
  double update() noexcept override;
  void reset() noexcept override;
  double tilt_rad() const noexcept override;  // NaN: it starts hanging

  bool balancing() const noexcept { return balancing_; }  // the LQR has the pendulum
  double energy_J() const noexcept { return energy_J_; }  // 0 upright at rest

  // What it was built with (the MCU build generates its configuration from it).
  const RwpSwingUpConfig& config() const noexcept { return cfg_; }

 private:
  RwpSwingUpConfig cfg_;
  RwpLqrController lqr_;
  bool balancing_ = false;
  double energy_J_ = 0;
};

}  // namespace hil::fw
