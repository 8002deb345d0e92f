// Two-wheeled robot: invariants, the paper's linear model and ours, sensors.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "hil/plant/two_wheeled_robot.hpp"
#include "hil/plant/two_wheeled_robot_config.hpp"

namespace hil::plant {
namespace {

constexpr double kDt = 1e-4;

TEST(TwoWheeledRobotInvariants, EnergyWheelAndYawMomentumConservedWhenCoasting) {
  TwoWheeledRobotParams p;
  p.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;
  p.motor.inductance_H = 0.0;
  TwoWheeledRobot robot{p};
  // Falls from 0.3 rad while turning and swings through (no floor) for 10 s: the turn's
  // centrifugal term works on the pitch, and the pitch changes the yaw inertia.
  robot.reset(std::array<double, 6>{0.0, 0.3, 1.0, 0.5, 0.0, 2.0});
  robot.set_actuators(std::array<double, 2>{0.0, 0.0});
  const double e0 = robot.total_energy_J();
  const double p0 = robot.wheel_momentum_Nms();
  const double y0 = robot.yaw_momentum_Nms();
  double max_e = 0.0, max_p = 0.0, max_y = 0.0, max_yaw_rate_change = 0.0;
  for (int k = 0; k < 100000; ++k) {
    robot.step(kDt);
    max_e = std::max(max_e, std::abs(robot.total_energy_J() - e0) / std::abs(e0));
    max_p = std::max(max_p, std::abs(robot.wheel_momentum_Nms() - p0) / std::abs(p0));
    max_y = std::max(max_y, std::abs(robot.yaw_momentum_Nms() - y0) / std::abs(y0));
    max_yaw_rate_change =
        std::max(max_yaw_rate_change, std::abs(robot.state()[TwoWheeledRobot::kYawRate] - 2.0));
  }
  std::printf("robot: max relative energy drift %.2e, wheel momentum %.2e, yaw momentum %.2e\n",
              max_e, max_p, max_y);
  EXPECT_LT(max_e, 1e-6);
  EXPECT_LT(max_p, 1e-6);
  EXPECT_LT(max_y, 1e-6);
  // Not a trivial conservation: the yaw rate itself changes as the body swings.
  EXPECT_GT(max_yaw_rate_change, 0.1);
}

TEST(TwoWheeledRobotInvariants, InductanceStoresEnergyConsistently) {
  // Work-energy with inductance: with V = 0 (brake) and R > 0 the energy (mechanical + L i^2)
  // only decreases.
  TwoWheeledRobotParams p;
  p.motor.inductance_H = 1e-3;
  TwoWheeledRobot robot{p};
  robot.reset(std::array<double, 8>{0.0, 0.2, 5.0, 0.0, 0.0, 3.0, 0.1, -0.05});
  double previous = robot.total_energy_J();
  for (int k = 0; k < 20000; ++k) {
    robot.step(kDt);
    const double e = robot.total_energy_J();
    ASSERT_LE(e, previous + 1e-12) << k;
    previous = e;
  }
}

TEST(TwoWheeledRobotLinear, PaperEq57And58GiveTheCheckedTransferFunction) {
  // psi/U = 188.55 s / (s^3 + 121.80 s^2 - 413.07 s - 10716.8) after cancelling s, computed here
  // by hand from A and B (eliminating theta): psi/U = (B4 s + A43 B3 - A33 B4) /
  // (s^3 - A33 s^2 - A42 s + A33 A42 - A43 A32), where A43 B3 = A33 B4 by the structure.
  const auto m = two_wheeled_robot_paper_linear_model(TwoWheeledRobotParams{});
  const double a32 = m.A(2, 1), a33 = m.A(2, 2), a42 = m.A(3, 1), a43 = m.A(3, 2);
  const double b3 = m.B(2), b4 = m.B(3);
  const double n1 = b4, n0 = a43 * b3 - a33 * b4;
  const double d2 = -a33, d1 = -a42, d0 = a33 * a42 - a32 * a43;
  EXPECT_NEAR(n1 / 188.55, 1.0, 1e-3);
  EXPECT_NEAR(n0, 0.0, 1e-9 * std::abs(n1));  // psi/U has no constant numerator term
  EXPECT_NEAR(d2 / 121.80, 1.0, 1e-3);
  EXPECT_NEAR(d1 / -413.07, 1.0, 1e-3);
  EXPECT_NEAR(d0 / -10716.8, 1.0, 1e-3);
}

TEST(TwoWheeledRobotLinear, OurModelWithThePapersTwoSimplificationsIsThePapersModel) {
  TwoWheeledRobotParams p;
  p.both_wheels_inertia = false;
  p.motor_speed_relative = false;
  const auto ours = two_wheeled_robot_linear_model(p);
  const auto paper = two_wheeled_robot_paper_linear_model(p);
  EXPECT_LT((ours.A - paper.A).cwiseAbs().maxCoeff(), 1e-9 * paper.A.cwiseAbs().maxCoeff());
  EXPECT_LT((ours.B - paper.B).cwiseAbs().maxCoeff(), 1e-9 * paper.B.cwiseAbs().maxCoeff());
}

TEST(TwoWheeledRobotLinear, AnalyticJacobianMatchesTheNonlinearModel) {
  for (const bool relative : {true, false}) {
    TwoWheeledRobotParams p;
    p.motor_speed_relative = relative;
    TwoWheeledRobot robot{p};
    const auto lin = two_wheeled_robot_linear_model(p);
    const double h = 1e-6;
    const double volts = p.hbridge.supply_V;
    // Columns: the 4 pitch states, then both duties together (the linear model's U on both
    // motors). The yaw states stay 0.
    for (int j = 0; j < 5; ++j) {
      std::array<double, 6> xp{}, xm{}, dp{}, dm{};
      std::array<double, 2> up{0.0, 0.0}, um{0.0, 0.0};
      if (j < 4) {
        xp[static_cast<std::size_t>(j)] = h;
        xm[static_cast<std::size_t>(j)] = -h;
      } else {
        up = {h, h};
        um = {-h, -h};
      }
      ASSERT_TRUE(robot.evaluate_derivative(xp, up, dp));
      ASSERT_TRUE(robot.evaluate_derivative(xm, um, dm));
      for (int i = 0; i < 4; ++i) {
        const double numeric =
            (dp[static_cast<std::size_t>(i)] - dm[static_cast<std::size_t>(i)]) / (2 * h);
        const double analytic = j < 4 ? lin.A(i, j) : lin.B(i) * volts;
        EXPECT_NEAR(numeric, analytic, 1e-5 * std::max(1.0, std::abs(analytic))) << i << "," << j;
      }
      // At upright the pitch moves do not turn the robot.
      EXPECT_NEAR(dp[TwoWheeledRobot::kYawRate], 0.0, 1e-12) << j;
    }
  }
}

TEST(TwoWheeledRobotSensors, AccelerometerSeesGravityTiltAndEncodersTheRelativeAngle) {
  TwoWheeledRobotParams p;
  p.imu.sample_rate_hz = 1e5;
  TwoWheeledRobot robot{p};
  // Held still: psi = 0.2, no speed. Before the first step the body is not accelerating yet only
  // if gravity is balanced; compare against the specific force computed from the model instead.
  robot.reset(std::array<double, 4>{1.0, 0.2, 0.0, 0.0});
  std::array<double, 3> f{}, w{};
  robot.imu_truth(f, w);
  std::array<int32_t, TwoWheeledRobot::kSensorCount> s{};
  robot.read_sensors(s);
  const double lsb = robot.imu().accel_lsb_per_m_s2();
  EXPECT_EQ(s[TwoWheeledRobot::kAccelX], std::lround(f[0] * lsb));
  EXPECT_EQ(s[TwoWheeledRobot::kAccelZ], std::lround(f[2] * lsb));
  // With g only (the axle's and body's accelerations removed) a_x / a_z = tan(psi).
  TwoWheeledRobotParams still = p;
  still.imu_distance_m = 0.0;  // at the axle ...
  TwoWheeledRobot at_axle{still};
  at_axle.reset(std::array<double, 4>{0.0, 0.2, 0.0, 0.0});
  at_axle.imu_truth(f, w);
  // ... the axle accelerates (r theta_dd), so a_x is not g sin psi; but a_z - g cos psi is the
  // projection of that acceleration only.
  TwoWheeledRobot::State x0 = TwoWheeledRobot::State::Zero();
  x0[TwoWheeledRobot::kPsi] = 0.2;
  const auto dx = at_axle.derivative(x0, {0.0, 0.0}, {false, false});
  const double axle_accel = p.wheel_radius_m * dx[TwoWheeledRobot::kThetaDot];
  EXPECT_NEAR(f[0], axle_accel * std::cos(0.2) + p.gravity_m_s2 * std::sin(0.2), 1e-12);
  EXPECT_NEAR(f[2], -axle_accel * std::sin(0.2) + p.gravity_m_s2 * std::cos(0.2), 1e-12);
  // Encoders: wheel relative to the body, theta + psi (no yaw: both wheels alike).
  EXPECT_EQ(s[TwoWheeledRobot::kLeftEncoder], robot.wheel_encoder().counts(1.2));
  EXPECT_EQ(s[TwoWheeledRobot::kRightEncoder], robot.wheel_encoder().counts(1.2));
  // Battery ADC: 8.4 V on a 0..10 V, 10-bit divider.
  EXPECT_EQ(s[TwoWheeledRobot::kBatteryAdc], std::lround(8.4 / 10.0 * 1023));
}

TEST(TwoWheeledRobotSensors, GyroSaturatesAtItsFullScale) {
  TwoWheeledRobotParams p;
  p.imu.gyro_full_scale_dps = 250.0;
  p.imu.sample_rate_hz = 1e5;
  TwoWheeledRobot robot{p};
  robot.reset(std::array<double, 4>{0.0, 0.0, 0.0, 10.0});  // 573 deg/s > 250
  std::array<int32_t, TwoWheeledRobot::kSensorCount> s{};
  robot.read_sensors(s);
  EXPECT_EQ(s[TwoWheeledRobot::kGyroY], -32768);  // psi_dot > 0 is a negative rate about y
}

TEST(TwoWheeledRobotConfig, BothMotorPresetsLoad) {
  const std::filesystem::path dir = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";
  const auto first = load_two_wheeled_robot_params(dir / "two_wheeled_robot.toml");
  EXPECT_DOUBLE_EQ(first.motor.torque_constant_Nm_A, 0.108);
  EXPECT_DOUBLE_EQ(first.motor.back_emf_V_s, 0.154);
  const auto second = load_two_wheeled_robot_params(dir / "two_wheeled_robot_motor2.toml");
  EXPECT_DOUBLE_EQ(second.motor.torque_constant_Nm_A, 1.37);
  EXPECT_DOUBLE_EQ(second.motor.back_emf_V_s, 1.79);
  EXPECT_DOUBLE_EQ(second.motor.resistance_ohm, 5.5);
  const auto paper = load_two_wheeled_robot_params(dir / "two_wheeled_robot_paper.toml");
  EXPECT_FALSE(paper.both_wheels_inertia);
  EXPECT_FALSE(paper.motor_speed_relative);
}

}  // namespace
}  // namespace hil::plant
