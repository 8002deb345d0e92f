#pragma once
// Parameters of the two-wheeled self-balancing robot (seed paper 002). SI units; defaults are the
// paper's Table 3 (first motor); presets add the second motor (Table 5). Values the paper does not
// give (encoders, IMU position, battery sense divider) are assumptions in docs/models.md.
#include <array>

#include "hil/plant/dc_motor.hpp"
#include "hil/plant/h_bridge.hpp"
#include "hil/plant/mpu6050_imu.hpp"
#include "hil/plant/potentiometer_adc.hpp"
#include "hil/plant/quadrature_encoder.hpp"

namespace hil::plant {

struct TwoWheeledRobotParams {
  double body_mass_kg = 0.247;        // m_p
  double body_inertia_kgm2 = 0.0018;  // J_p, about the wheel axle (paper eq. 1 and 10)
  double com_height_m = 0.08;         // L, axle to the body's centre of mass
  double wheel_mass_kg = 0.032;       // m_r, each wheel
  double wheel_inertia_kgm2 = 6e-6;   // J_r, each wheel about its axle
  double wheel_radius_m = 0.0204;     // r
  double gravity_m_s2 = 9.81;
  // Both motors drive (torque 2 tau). true: both wheels' mass and inertia count (physical);
  // false: only one wheel's, as the paper's eq. 40 / 51 / 57-58 have it.
  bool both_wheels_inertia = true;
  // true: back-emf and motor friction act on the wheel speed relative to the body, theta_d + psi_d
  // (the motors are on the body; physical); false: on theta_d alone (the paper).
  bool motor_speed_relative = true;
  DcMotorParams motor{10.5, 0.0, 0.108, 0.154, 1.0, 0.0, 0.0, 1e-3};  // each motor, Table 3
  // TB6612FNG fed by the battery: supply_V is the battery voltage (2 x 18650, 8.4 V full).
  HBridgeParams hbridge{8.4, 1.0, HBridgeParams::ZeroDutyMode::kBrake, 0.0, 0.0, 20000.0};
  EncoderParams wheel_encoder{360};  // x4 counts per wheel turn relative to the body
  Mpu6050Params imu;
  double imu_distance_m = 0.08;  // axle to the IMU along the body axis
  // Yaw (turning): not in the paper, which is planar; assumptions in docs/models.md. The body is
  // taken as the paper's l x l x h box (l 0.1 m, h 0.14 m) with the wheels just outside it.
  double track_width_m = 0.11;             // W, between the two wheels' contact points
  double body_yaw_inertia_kgm2 = 4.12e-4;  // I_z, about the body axis through its centre of mass
  double body_roll_inertia_kgm2 =
      6.09e-4;  // I_x, about the forward axis through the centre of mass
  // Battery voltage through a divider into the PIC's 10-bit ADC: 0 .. 10 V over 0 .. 1023.
  PotentiometerAdcParams battery_adc{10, 0.0, 10.0, 0.0, 21};
  double rate_hz = 10000;
  // [theta_rad, psi_rad, theta_dot_rad_s, psi_dot_rad_s, yaw_rad, yaw_rate_rad_s]; theta the
  // mean wheel angle (positive rolls +x), psi body pitch from upright, positive leaning towards -x
  // (the paper's sign), yaw positive turning left (counter-clockwise seen from above).
  std::array<double, 6> initial_state{};
};

// The yaw inertia Y(psi) = Y0 + k sin^2(psi) of these parameters (two_wheeled_robot.hpp): Y0, the
// robot upright, and k. The model and the parameter check both use them.
double robot_yaw_inertia_upright_kgm2(const TwoWheeledRobotParams& p) noexcept;
double robot_yaw_inertia_tilt_kgm2(const TwoWheeledRobotParams& p) noexcept;

}  // namespace hil::plant
