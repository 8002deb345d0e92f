// Transfer functions: the Bytronics pendulum at 100 Hz and the robot's psi/U.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hil/model/c2d.hpp"
#include "hil/model/linearize.hpp"
#include "hil/model/transfer_function.hpp"
#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/two_wheeled_robot.hpp"

namespace hil::model {
namespace {

TransferFunction discrete_tf(const StateSpace& c, double ts) {
  const auto d = c2d_zoh(c.A, c.B, ts);
  return minimal(ss_to_tf(StateSpace{d.Phi, d.Gamma, c.C, c.D, ts}));
}

std::vector<double> sorted_real_poles(const TransferFunction& tf) {
  std::vector<double> p;
  for (const auto& z : tf.poles) p.push_back(z.real());
  std::sort(p.begin(), p.end());
  return p;
}

TEST(TransferFunctionBytronics, InvertedPendulumAt100HzFromThePublishedTf) {
  // Gp(s) = 1 / (1 - 0.0264 s^2) -> ZOH at 100 Hz. The paper prints (1 - z) and poles
  // 1.0653 / 0.9387 (typos); the exact result is -0.001895 (z + 1) / ((z - 1.0635)(z - 0.9403)):
  // the seed notes' "+0.001895" drops the sign, which the DC gain Gp(1) = +1 requires.
  const StateSpace gp = tf_to_ss({1.0}, {-0.0264, 0.0, 1.0});
  const auto tf = discrete_tf(gp, 0.01);
  ASSERT_EQ(tf.num.size(), 2U);
  ASSERT_EQ(tf.den.size(), 3U);
  EXPECT_NEAR(tf.num[0], -0.001895, 0.5e-6);
  EXPECT_NEAR(tf.num[1], -0.001895, 0.5e-6);
  const auto poles = sorted_real_poles(tf);
  EXPECT_NEAR(poles[0], 0.9403, 0.5e-4);
  EXPECT_NEAR(poles[1], 1.0635, 0.5e-4);
  // DC gain: num(1) / den(1) = +1.
  const double dc = (tf.num[0] + tf.num[1]) / (tf.den[0] + tf.den[1] + tf.den[2]);
  EXPECT_NEAR(dc, 1.0, 1e-9);
}

TEST(TransferFunctionBytronics, ModelLinearisationIsServoTimesPendulum) {
  // Our cart-pendulum, linearised upright with the servo drive, from the actuator to the tip
  // position y = x + L theta: exactly G(s) Gp(s) scaled by the reference gain.
  plant::CartPendulum cart{plant::CartPendulumParams{}};
  const std::vector<double> x0(4, 0.0), u0(1, 0.0);
  const auto lin = linearize(cart, x0, u0);
  StateSpace sys{lin.A, lin.B, Eigen::MatrixXd::Zero(1, 4), Eigen::MatrixXd::Zero(1, 1), 0.0};
  sys.C(0, plant::CartPendulum::kX) = 1.0;
  sys.C(0, plant::CartPendulum::kTheta) = cart.params().length_m;
  const auto tf = minimal(ss_to_tf(sys));
  // Expected: 0.25 / ((1 + 0.023 s + 0.00027 s^2)(1 - 0.0264 s^2)), as a monic denominator.
  const double k = 0.25 / (0.00027 * -0.0264);
  ASSERT_EQ(tf.num.size(), 1U) << tf.num.size();
  EXPECT_NEAR(tf.num[0] / k, 1.0, 1e-6);
  const std::vector<double> den_expected = {1.0, 0.023 / 0.00027, (1.0 / 0.00027) - 1.0 / 0.0264,
                                            -0.023 / 0.00027 / 0.0264, -1.0 / (0.00027 * 0.0264)};
  ASSERT_EQ(tf.den.size(), 5U);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(tf.den[i] / den_expected[i], 1.0, 1e-6) << i;
  }
}

TEST(TransferFunctionRobot, PaperModelPsiOverU) {
  const auto m = plant::two_wheeled_robot_paper_linear_model(plant::TwoWheeledRobotParams{});
  StateSpace sys{m.A, m.B, Eigen::MatrixXd::Zero(1, 4), Eigen::MatrixXd::Zero(1, 1), 0.0};
  sys.C(0, 1) = 1.0;
  const auto tf = minimal(ss_to_tf(sys));
  // 188.55 s / (s^3 + 121.80 s^2 - 413.07 s - 10716.8), within 0.1 % per coefficient.
  ASSERT_EQ(tf.cancelled_pairs, 1);
  ASSERT_EQ(tf.num.size(), 2U);
  ASSERT_EQ(tf.den.size(), 4U);
  EXPECT_NEAR(tf.num[0] / 188.55, 1.0, 1e-3);
  EXPECT_EQ(tf.num[1], 0.0);
  EXPECT_NEAR(tf.den[1] / 121.80, 1.0, 1e-3);
  EXPECT_NEAR(tf.den[2] / -413.07, 1.0, 1e-3);
  EXPECT_NEAR(tf.den[3] / -10716.8, 1.0, 1e-3);
  std::printf("paper eq. 57-58: psi/U = %.4f s / (s^3 + %.4f s^2 + %.4f s + %.4f)\n", tf.num[0],
              tf.den[1], tf.den[2], tf.den[3]);
}

TEST(TransferFunctionRobot, OwnModelPsiOverUBesideThePapers) {
  // Our nonlinear model, numerically linearised, per volt (B / battery voltage).
  for (const bool motor2 : {false, true}) {
    plant::TwoWheeledRobotParams p;
    if (motor2) {
      p.motor.torque_constant_Nm_A = 1.37;
      p.motor.back_emf_V_s = 1.79;
      p.motor.resistance_ohm = 5.5;
    }
    plant::TwoWheeledRobot robot{p};
    // The pitch block, both motors at the same duty (B's two columns summed); at upright the
    // yaw block is decoupled from it.
    const auto full = linearize(robot, std::vector<double>(6, 0.0), std::vector<double>(2, 0.0));
    EXPECT_LT(full.A.topRightCorner(4, 2).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(full.A.bottomLeftCorner(2, 4).cwiseAbs().maxCoeff(), 1e-9);
    struct {
      Eigen::MatrixXd A, B;
    } lin{full.A.topLeftCorner(4, 4), full.B.topRows(4).rowwise().sum()};
    StateSpace sys{lin.A, lin.B / p.hbridge.supply_V, Eigen::MatrixXd::Zero(1, 4),
                   Eigen::MatrixXd::Zero(1, 1), 0.0};
    sys.C(0, 1) = 1.0;
    const auto tf = minimal(ss_to_tf(sys), 1e-6);
    const auto analytic = plant::two_wheeled_robot_linear_model(p);
    EXPECT_LT((lin.A - analytic.A).cwiseAbs().maxCoeff(), 1e-6 * analytic.A.cwiseAbs().maxCoeff());
    ASSERT_EQ(tf.den.size(), 4U);
    // The relative back-emf adds damping on psi_dot: the s^2 coefficient grows, the constant
    // term (gravity x back-emf) stays that of the paper's structure.
    std::printf("own model (%s): psi/U = %.4f s / (s^3 + %.4f s^2 + %.4f s + %.4f)\n",
                motor2 ? "motor 2" : "motor 1", tf.num[0], tf.den[1], tf.den[2], tf.den[3]);
    EXPECT_GT(tf.den[1], 0.0);
    EXPECT_LT(tf.den[3], 0.0);  // still one unstable pole
  }
}

TEST(TransferFunctionGeneric, RoundTripAndCancellation) {
  // (s + 2) / ((s + 2)(s + 3)) -> 1 / (s + 3).
  const StateSpace sys = tf_to_ss({1.0, 2.0}, {1.0, 5.0, 6.0});
  const auto full = ss_to_tf(sys);
  EXPECT_NEAR(full.num[0], 1.0, 1e-12);
  EXPECT_NEAR(full.num[1], 2.0, 1e-12);
  const auto tf = minimal(full);
  EXPECT_EQ(tf.cancelled_pairs, 1);
  ASSERT_EQ(tf.den.size(), 2U);
  EXPECT_NEAR(tf.den[1], 3.0, 1e-9);
}

}  // namespace
}  // namespace hil::model
