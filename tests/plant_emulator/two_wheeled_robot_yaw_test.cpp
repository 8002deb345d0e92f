// Two-wheeled robot with two motors: the turning (yaw) degree of freedom.
//
// The equations of motion are checked against an independent derivation: this file writes the
// kinetic energy from first principles (3-D velocities of the wheel centres and the body's centre
// of mass, the body's angular velocity in its own axes with a diagonal inertia tensor) and gets
// the accelerations by Euler-Lagrange with numerical derivatives of that energy. The plant's
// closed form (Y0, k in its header) appears nowhere here.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>

#include "hil/plant/two_wheeled_robot.hpp"

namespace hil::plant {
namespace {

using Vec3 = Eigen::Vector3d;
using Q = Eigen::Vector3d;  // generalised coordinates [theta, psi, yaw] or their rates

// Kinetic energy from first principles. Heading h = (cos yaw, sin yaw, 0), lateral (left)
// l = (-sin yaw, cos yaw, 0), up u. The body's axis leans by psi towards -h.
double kinetic_energy_J(const TwoWheeledRobotParams& p, const Q& q, const Q& qd) {
  const double yaw = q[2], psi = q[1];
  const Vec3 h(std::cos(yaw), std::sin(yaw), 0.0), lat(-std::sin(yaw), std::cos(yaw), 0.0),
      up(0.0, 0.0, 1.0);
  const double r = p.wheel_radius_m, w = p.track_width_m, L = p.com_height_m;
  const Vec3 axle_velocity = r * qd[0] * h;
  double t = 0.0;
  for (const double side : {1.0, -1.0}) {  // +1 the left wheel (on +lat), -1 the right
    // Wheel centre at axle + side W/2 lat; d(lat)/dt = -yaw_d h.
    const Vec3 v = axle_velocity - side * 0.5 * w * qd[2] * h;
    const double spin = qd[0] - side * 0.5 * w / r * qd[2];  // rolling without slip
    t += 0.5 * p.wheel_mass_kg * v.squaredNorm() + 0.5 * p.wheel_inertia_kgm2 * spin * spin +
         0.5 * (0.5 * p.wheel_inertia_kgm2) * qd[2] * qd[2];  // thin disc about a diameter
  }
  // Body: centre of mass at axle + L e, e = -sin(psi) h + cos(psi) u.
  const Vec3 e_dot =
      -std::cos(psi) * qd[1] * h - std::sin(psi) * qd[2] * lat - std::sin(psi) * qd[1] * up;
  const Vec3 v_com = axle_velocity + L * e_dot;
  const Vec3 omega = -qd[1] * lat + qd[2] * up;
  const Vec3 bx = std::cos(psi) * h + std::sin(psi) * up, by = lat,
             bz = -std::sin(psi) * h + std::cos(psi) * up;
  const double i_pitch = p.body_inertia_kgm2 - p.body_mass_kg * L * L;  // about the centre of mass
  t += 0.5 * p.body_mass_kg * v_com.squaredNorm() +
       0.5 * (p.body_roll_inertia_kgm2 * std::pow(omega.dot(bx), 2) +
              i_pitch * std::pow(omega.dot(by), 2) +
              p.body_yaw_inertia_kgm2 * std::pow(omega.dot(bz), 2));
  return t;
}

// Euler-Lagrange: M(q) q_dd = Q + dT/dq - dV/dq - (d2T/dqd dq) qd, by central differences.
Q lagrange_accelerations(const TwoWheeledRobotParams& p, const Q& q, const Q& qd,
                         const Q& generalised_force) {
  const double eps = 1e-4;
  auto T = [&](const Q& a, const Q& b) { return kinetic_energy_J(p, a, b); };
  Eigen::Matrix3d mass;
  Q rhs = generalised_force;
  for (int i = 0; i < 3; ++i) {
    const Q ei = Q::Unit(i) * eps;
    for (int j = 0; j < 3; ++j) {
      const Q ej = Q::Unit(j) * eps;
      // T is quadratic in qd: this second difference is exact up to rounding.
      mass(i, j) =
          (T(q, qd + ei + ej) - T(q, qd + ei - ej) - T(q, qd - ei + ej) + T(q, qd - ei - ej)) /
          (4 * eps * eps);
      const double mixed =
          (T(q + ej, qd + ei) - T(q + ej, qd - ei) - T(q - ej, qd + ei) + T(q - ej, qd - ei)) /
          (4 * eps * eps);
      rhs[i] -= mixed * qd[j];
    }
    rhs[i] += (T(q + ei, qd) - T(q - ei, qd)) / (2 * eps);
  }
  // V = m_p g L cos(psi): -dV/dpsi.
  rhs[1] += p.body_mass_kg * p.gravity_m_s2 * p.com_height_m * std::sin(q[1]);
  return mass.ldlt().solve(rhs);
}

// The motors' torques on the relative angles rel_L,R = theta -/+ W/(2r) yaw + psi, by virtual work
// Q = sum tau_j d(rel_j)/dq; motor law tau = n K_t (V - n K_e w) / R_a (no friction in the preset).
Q motor_generalised_force(const TwoWheeledRobotParams& p, const Q& qd, double left_V,
                          double right_V) {
  const double g = p.track_width_m / (2 * p.wheel_radius_m), n = p.motor.gear_ratio;
  const std::array<Q, 2> jacobian = {Q(1.0, 1.0, -g), Q(1.0, 1.0, g)};  // left, right
  const std::array<double, 2> volts = {left_V, right_V};
  Q force = Q::Zero();
  for (std::size_t j = 0; j < 2; ++j) {
    const double w = jacobian[j].dot(qd);
    const double tau = n * p.motor.torque_constant_Nm_A *
                       (volts[j] - n * p.motor.back_emf_V_s * w) / p.motor.resistance_ohm;
    force += tau * jacobian[j];
  }
  return force;
}

TEST(TwoWheeledRobotYaw, AccelerationsAgreeWithAnIndependentLagrangeDerivation) {
  TwoWheeledRobotParams p;  // physical: both wheels' inertia, motor speed relative to the body
  p.motor.inductance_H = 0.0;
  TwoWheeledRobot robot{p};
  const std::array<std::array<double, 8>, 4> states = {{
      {0.0, 0.3, 1.0, 0.5, 0.0, 2.0, 0, 0},
      {2.0, -0.7, -3.0, 1.5, 1.0, -4.0, 0, 0},
      {0.0, 1.2, 0.0, 0.0, -2.0, 6.0, 0, 0},
      {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0},
  }};
  const std::array<std::array<double, 2>, 3> volts = {{{0.0, 0.0}, {3.0, -2.0}, {-6.0, 1.0}}};
  double worst = 0.0;
  for (const auto& s : states) {
    for (const auto& v : volts) {
      TwoWheeledRobot::State x;
      for (int i = 0; i < 8; ++i) x[i] = s[static_cast<std::size_t>(i)];
      const auto dx = robot.derivative(x, {v[0], v[1]}, {false, false});
      const Q q(s[0], s[1], s[4]), qd(s[2], s[3], s[5]);
      const Q expected =
          lagrange_accelerations(p, q, qd, motor_generalised_force(p, qd, v[0], v[1]));
      const Q got(dx[TwoWheeledRobot::kThetaDot], dx[TwoWheeledRobot::kPsiDot],
                  dx[TwoWheeledRobot::kYawRate]);
      for (int i = 0; i < 3; ++i) {
        const double err = std::abs(got[i] - expected[i]) / std::max(1.0, std::abs(expected[i]));
        worst = std::max(worst, err);
        EXPECT_NEAR(got[i], expected[i], 1e-5 * std::max(1.0, std::abs(expected[i])))
            << "state " << s[1] << " volts " << v[0] << "," << v[1] << " q_dd[" << i << "]";
      }
    }
  }
  std::printf("robot yaw: worst relative disagreement with the Lagrange derivation %.2e\n", worst);
}

TEST(TwoWheeledRobotYaw, EqualDutiesNeverTurnAndEncodersAgree) {
  TwoWheeledRobot robot{TwoWheeledRobotParams{}};
  robot.reset(std::array<double, 4>{0.0, 0.05, 0.0, 0.0});
  for (int k = 0; k < 20000; ++k) {
    const double d = 0.3 * std::sin(k * 1e-3);
    robot.set_actuators(std::array<double, 2>{d, d});
    robot.step(1e-4);
  }
  EXPECT_EQ(robot.state()[TwoWheeledRobot::kYaw], 0.0);
  EXPECT_EQ(robot.state()[TwoWheeledRobot::kYawRate], 0.0);
  std::array<int32_t, TwoWheeledRobot::kSensorCount> s{};
  robot.read_sensors(s);
  EXPECT_EQ(s[TwoWheeledRobot::kLeftEncoder], s[TwoWheeledRobot::kRightEncoder]);
  EXPECT_EQ(s[TwoWheeledRobot::kGyroZ], 0);
}

TEST(TwoWheeledRobotYaw, OppositeDutiesSpinInPlaceAtTheBackEmfSpeed) {
  // Right forward, left back at the same |duty|: the pitch sees no net torque and stays upright;
  // the yaw rate settles where the back-emf of the wheels' speed difference balances the voltage
  // difference: W/(2r) yaw_rate = dV / (2 n K_e) per wheel (no friction in the defaults).
  TwoWheeledRobotParams p;
  p.imu.sample_rate_hz = 1e4;
  TwoWheeledRobot robot{p};
  robot.reset(std::array<double, 4>{0.0, 0.0, 0.0, 0.0});
  const double duty = 0.1;
  for (int k = 0; k < 20000; ++k) {  // 2 s, ~60 time constants of the yaw's back-emf damping
    robot.set_actuators(std::array<double, 2>{-duty, duty});
    robot.step(1e-4);
  }
  const double dv = 2 * duty * p.hbridge.supply_V;
  const double g = p.track_width_m / (2 * p.wheel_radius_m);
  const double expected = dv / (2 * g * p.motor.gear_ratio * p.motor.back_emf_V_s);
  const double yaw_rate = robot.state()[TwoWheeledRobot::kYawRate];
  EXPECT_NEAR(yaw_rate, expected, 1e-9 * expected);
  EXPECT_GT(yaw_rate, 1.0);  // turns left (positive yaw) when the right wheel leads
  EXPECT_EQ(robot.state()[TwoWheeledRobot::kPsi], 0.0);
  EXPECT_EQ(robot.state()[TwoWheeledRobot::kTheta], 0.0);
  // The sensors: the right wheel counts up, the left down; gyro_z reads the yaw rate; no lateral
  // force (the axle centre does not move, the IMU is on the turning axis).
  std::array<int32_t, TwoWheeledRobot::kSensorCount> s{};
  robot.read_sensors(s);
  EXPECT_GT(s[TwoWheeledRobot::kRightEncoder], 100);
  EXPECT_EQ(s[TwoWheeledRobot::kLeftEncoder], -s[TwoWheeledRobot::kRightEncoder] - 1);  // floor
  EXPECT_NEAR(s[TwoWheeledRobot::kGyroZ] / robot.imu().gyro_lsb_per_rad_s(), yaw_rate,
              1.0 / robot.imu().gyro_lsb_per_rad_s());
  EXPECT_EQ(s[TwoWheeledRobot::kAccelY], 0);
}

TEST(TwoWheeledRobotYaw, ATurnWhileDrivingLoadsTheAccelerometerSideways) {
  // Rolling forward at v while turning at yaw_rate: the IMU (above the axle) sees the centripetal
  // v yaw_rate to the left, plus the Coriolis term of its own pitch motion.
  TwoWheeledRobotParams p;
  p.imu.sample_rate_hz = 1e5;
  TwoWheeledRobot robot{p};
  const double theta_dot = 10.0, yaw_rate = 1.5;
  robot.reset(std::array<double, 6>{0.0, 0.0, theta_dot, 0.0, 0.0, yaw_rate});
  std::array<double, 3> f{}, w{};
  robot.imu_truth(f, w);
  EXPECT_NEAR(f[1], p.wheel_radius_m * theta_dot * yaw_rate, 1e-12);
  EXPECT_NEAR(w[2], yaw_rate, 1e-15);
  EXPECT_NEAR(w[0], 0.0, 1e-15);
}

}  // namespace
}  // namespace hil::plant
