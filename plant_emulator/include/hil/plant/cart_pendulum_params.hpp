#pragma once
// Parameters of the Bytronics PCS cart-pendulum (seed paper 001). SI units; the defaults reproduce
// the manufacturer's transfer functions the paper quotes; values the paper does not give (masses,
// the DC-motor drive, the converters) are assumptions documented in docs/models.md.
#include <array>
#include <cstdint>

#include "hil/plant/dc_motor.hpp"
#include "hil/plant/h_bridge.hpp"
#include "hil/plant/potentiometer_adc.hpp"

namespace hil::plant {

struct CartPendulumParams {
  // kServo: the cart follows the manufacturer's position loop G(s) = 1/(1 + a1 s + a2 s^2) and
  // the actuator signal is its reference; kDcMotor: the actuator is an H-bridge duty on a DC motor
  // that drives the belt, and the pendulum's reaction on the cart is modelled.
  enum class Drive : std::uint8_t { kServo, kDcMotor };
  Drive drive = Drive::kServo;

  double servo_a1_s = 0.023;                 // a1 of G(s)
  double servo_a2_s2 = 0.00027;              // a2 of G(s)
  double servo_reference_m_per_unit = 0.25;  // x_ref = sat(u, -1, 1) * this

  double cart_mass_kg = 1.0;        // M (moving cart, belt and reflected rotor), DC-motor drive
  double cart_friction_Ns_m = 0.0;  // viscous, cart to rail
  double pulley_radius_m = 0.02;    // belt pulley on the motor output
  DcMotorParams motor{2.0, 0.0, 0.03, 0.03, 1.0, 0.0, 0.0, 1e-3};
  HBridgeParams hbridge{12.0, 1.0, HBridgeParams::ZeroDutyMode::kBrake, 0.0, 0.0, 20000.0};

  double tip_mass_kg = 0.1;    // m_t, the weight at the free end
  double rod_mass_kg = 0.0;    // m_r, uniform rod from pivot to tip
  double length_m = 0.258984;  // L, pivot to tip mass; L / g = 0.0264 s^2 (Gp of the paper)
  double pivot_friction_Nms = 0.0;
  double gravity_m_s2 = 9.81;

  double angle_limit_rad = 0.5235987755982988;  // end stops at +-30 deg from upright
  double travel_limit_m = 0.25;                 // cart travel +-0.25 m
  double pendulum_restitution = 0.5;            // e of the pendulum end stops, [0, 1]
  double cart_restitution = 0.5;                // e of the cart travel stops, [0, 1]
  // An impact slower than this (rad/s for the pendulum, m/s for the cart) leaves the body resting
  // against the stop instead of bouncing (no Zeno chatter).
  double rest_speed = 1e-3;
  // The limit switches at the stops (sensor channel end_stop_switches): a switch is closed while
  // its body is within this distance of the stop, or touched it during the plant step.
  double cart_switch_zone_m = 0.002;
  double pendulum_switch_zone_rad = 0.00872664625997164788;  // 0.5 deg

  PotentiometerAdcParams position_adc{12, -0.3, 0.3, 0.0, 11};  // x, m
  PotentiometerAdcParams angle_adc{12, -0.6, 0.6, 0.0, 12};     // theta, rad

  double rate_hz = 10000;
  std::array<double, 4> initial_state{};  // [x_m, x_dot_m_s, theta_rad, theta_dot_rad_s]

  double pendulum_mass_kg() const noexcept { return tip_mass_kg + rod_mass_kg; }
  // Pivot to the pendulum's centre of mass.
  double com_distance_m() const noexcept {
    return (tip_mass_kg * length_m + rod_mass_kg * 0.5 * length_m) / pendulum_mass_kg();
  }
  // Pendulum about the pivot.
  double pivot_inertia_kgm2() const noexcept {
    return tip_mass_kg * length_m * length_m + rod_mass_kg * length_m * length_m / 3.0;
  }
};

}  // namespace hil::plant
