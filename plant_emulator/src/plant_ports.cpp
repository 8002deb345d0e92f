#include "hil/plant/plant_ports.hpp"

#include <cmath>
#include <cstdint>

#include "hil/plant/mpu6050_imu.hpp"
#include "hil/plant/potentiometer_adc.hpp"
#include "hil/plant/quadrature_encoder.hpp"

namespace hil::plant {
namespace {

using link::PortDescriptor;
using link::PortKind;

constexpr double kQ15 = 1.0 / 32767.0;  // duty per Q15 code (link::duty_from_q15)

PortDescriptor encoder_port(std::string_view name, const EncoderParams& e,
                            std::string_view meaning) {
  return {name,   PortKind::kQuadratureCounts, 32, "rad", QuadratureEncoder(e).quantum_rad(), 0, 1,
          meaning};
}

// value = value_at_zero + code * quantum; as sign * (code - zero_code) * scale the zero code is
// rounded to a whole code (the descriptor is then within half a code of the converter).
PortDescriptor adc_port(std::string_view name, std::string_view unit,
                        const PotentiometerAdcParams& a, std::string_view meaning) {
  const PotentiometerAdc adc(a);
  const double q = adc.quantum();
  return {name,
          PortKind::kAdcCode,
          static_cast<uint8_t>(a.bits),
          unit,
          std::abs(q),
          static_cast<int32_t>(std::llround(-a.value_at_zero / q)),
          static_cast<int8_t>(q < 0 ? -1 : 1),
          meaning};
}

PortDescriptor imu_port(std::string_view name, std::string_view unit, double lsb_per_unit,
                        std::string_view meaning) {
  return {name, PortKind::kImuRegister, 16, unit, 1.0 / lsb_per_unit, 0, 1, meaning};
}

PortDescriptor duty_port(std::string_view name, std::string_view unit, double unit_per_duty,
                         std::string_view meaning) {
  return {name, PortKind::kPwmDuty, 16, unit, unit_per_duty * kQ15, 0, 1, meaning};
}

}  // namespace

PortTables<2, 1> rwp_ports(const RwpParams& p) {
  PortTables<2, 1> t;
  t.sensors[0] = encoder_port("pendulum_angle", p.pendulum_encoder,
                              "theta; 0 = upright; positive = the side where gravity's "
                              "torque M g d sin(theta) is positive; code = floor(theta / scale)");
  t.sensors[1] = encoder_port("motor_shaft_angle", p.motor_encoder,
                              "motor shaft relative to the pendulum body = gear_ratio x (wheel "
                              "angle - theta) (gearbox output with backlash); 0 when the wheel "
                              "angle equals theta; positive = the wheel turning positively "
                              "relative to the body");
  t.actuators[0] = duty_port("motor_duty", "1", 1.0,
                             "H-bridge duty, -1 .. 1 of the supply; positive accelerates the wheel "
                             "positively and, by reaction, the pendulum towards negative theta");
  return t;
}

PortTables<3, 1> cart_pendulum_ports(const CartPendulumParams& p) {
  PortTables<3, 1> t;
  t.sensors[0] = adc_port("cart_position", "m", p.position_adc,
                          "x potentiometer; 0 = centre of the rail, positive = +x (the side "
                          "positive theta leans to); zero code rounded to a whole code");
  t.sensors[1] = adc_port("pendulum_angle", "rad", p.angle_adc,
                          "theta potentiometer; 0 = upright, positive = leaning towards +x; zero "
                          "code rounded to a whole code");
  t.sensors[2] = {"end_stop_switches",
                  PortKind::kDigitalInputs,
                  4,
                  "1",
                  1.0,
                  0,
                  1,
                  "limit switches, bit = 1 while closed: bit 0 cart at the -x end of the rail, bit "
                  "1 at the +x end, bit 2 pendulum on its -theta stop, bit 3 on its +theta stop; "
                  "closed within stops.*_switch_zone of a stop or after touching it in the step"};
  if (p.drive == CartPendulumParams::Drive::kServo) {
    t.actuators[0] = duty_port("cart_position_reference", "m", p.servo_reference_m_per_unit,
                               "servo drive: x_ref = sat(u, -1, 1) x servo_reference_m_per_unit; "
                               "positive moves the cart towards +x");
  } else {
    t.actuators[0] = duty_port("motor_duty", "1", 1.0,
                               "DC-motor drive: H-bridge duty, -1 .. 1 of the supply; positive "
                               "drives the cart towards +x");
  }
  return t;
}

PortTables<9, 2> two_wheeled_robot_ports(const TwoWheeledRobotParams& p) {
  PortTables<9, 2> t;
  const Mpu6050Imu imu(p.imu);
  const double a = imu.accel_lsb_per_m_s2();
  const double g = imu.gyro_lsb_per_rad_s();
  t.sensors[0] =
      encoder_port("left_wheel_angle", p.wheel_encoder,
                   "left wheel relative to the body: theta - W/(2 r) yaw + psi (0 when that is 0); "
                   "positive = the wheel rolling towards +x relative to the body");
  t.sensors[1] = encoder_port(
      "right_wheel_angle", p.wheel_encoder,
      "right wheel relative to the body: theta + W/(2 r) yaw + psi (0 when that is 0); "
      "positive = the wheel rolling towards +x relative to the body (as the left one: the "
      "mirrored motor's counts are already negated)");
  t.sensors[2] = imu_port("accel_x", "m/s^2", a,
                          "specific force along the IMU's x axis (body, forward: +x when upright); "
                          "includes bias and noise");
  t.sensors[3] = imu_port("accel_y", "m/s^2", a,
                          "specific force along y (the axle, positive to the left): the turn's "
                          "centripetal and Coriolis terms; 0 while the robot does not turn");
  t.sensors[4] =
      imu_port("accel_z", "m/s^2", a, "specific force along the body axis, up: +g upright at rest");
  t.sensors[5] = imu_port("gyro_x", "rad/s", g,
                          "rate about x (body forward) = yaw_rate sin(psi); 0 while not turning");
  t.sensors[6] = imu_port("gyro_y", "rad/s", g,
                          "rate about y (the axle) = -psi_dot (psi positive leaning towards -x)");
  t.sensors[7] =
      imu_port("gyro_z", "rad/s", g,
               "rate about z (the body axis) = yaw_rate cos(psi); positive turning left");
  t.sensors[8] = adc_port("battery_voltage", "V", p.battery_adc,
                          "battery (bridge supply) voltage through the divider into the ADC");
  t.actuators[0] = duty_port("left_motor_duty", "1", 1.0,
                             "left motor's H-bridge duty, -1 .. 1 of the battery; positive turns "
                             "the left wheel towards +x relative to the body (its encoder "
                             "counting up); left above right turns the robot right (yaw down)");
  t.actuators[1] = duty_port("right_motor_duty", "1", 1.0,
                             "right motor's H-bridge duty, -1 .. 1 of the battery; positive turns "
                             "the right wheel towards +x relative to the body (its encoder "
                             "counting up); right above left turns the robot left (yaw up)");
  return t;
}

}  // namespace hil::plant
