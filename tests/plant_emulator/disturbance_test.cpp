// A scenario's external loads (Plant::set_disturbances) as physics: the work a load does is the
// change of the mechanical energy (frictionless, motors coasting), and a short impulse changes
// the generalized momenta by the impulse, through the papers' mass matrices computed here from
// the parameters, not from the plants' code.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/two_wheeled_robot.hpp"
#include "rwp_test_support.hpp"

namespace hil::plant {
namespace {

constexpr double kDt = 1e-4;  // 10 kHz

TEST(RwpDisturbance, NamesOneTorqueOnThePendulum) {
  ReactionWheelPendulum plant{RwpParams{}};
  ASSERT_EQ(plant.disturbance_names().size(), 1u);
  EXPECT_EQ(plant.disturbance_names()[0], "pendulum_torque_Nm");
}

// Work-energy theorem: with no friction and the bridge coasting, E(t) - E(0) = tau (theta(t) -
// theta(0)) for a constant torque tau on the pendulum.
TEST(RwpDisturbance, AConstantTorqueDoesItsWorkOnTheEnergy) {
  RwpParams params = test::frictionless_params();
  params.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;
  auto plant = test::make_rwp(params, {0.3, 0.5, 0.0, 10.0});
  plant.set_actuators(std::array<double, 1>{0.0});
  const double tau_Nm = 0.05;
  plant.set_disturbances(std::array<double, 1>{tau_Nm});
  const double e0 = plant.total_energy_J(), theta0 = plant.state()[0];
  double worst = 0;
  for (int k = 0; k < 50000; ++k) {
    plant.step(kDt);
    const double work = tau_Nm * (plant.state()[0] - theta0);
    worst = std::max(worst, std::abs(plant.total_energy_J() - e0 - work));
  }
  EXPECT_GT(std::abs(plant.state()[0] - theta0), 1.0) << "the test must move the pendulum far";
  EXPECT_LT(worst, 1e-9);
  std::printf("rwp: |E - E0 - tau dtheta| over 5 s: %.3g J\n", worst);
}

// From rest upright with the bridge coasting, an impulse J over 1 ms gives theta_dot = J / J_p
// (J_p: the whole moving body about the pivot) up to gravity's and the torque's O(dt) terms, and
// leaves the wheel's speed: the torque acts on the body, not between body and wheel.
TEST(RwpDisturbance, AnImpulseGivesThePendulumItsMomentum) {
  RwpParams params = test::frictionless_params();
  params.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;
  auto plant = test::make_rwp(params, {0.0, 0.0, 0.0, 0.0});
  plant.set_actuators(std::array<double, 1>{0.0});
  const double impulse_Nms = 2e-3, spread_s = 1e-3;
  plant.set_disturbances(std::array<double, 1>{impulse_Nms / spread_s});
  for (int k = 0; k < 10; ++k) plant.step(kDt);
  plant.set_disturbances(std::array<double, 1>{0.0});
  EXPECT_NEAR(plant.state()[1], impulse_Nms / params.pendulum_inertia_kgm2,
              1e-4 * impulse_Nms / params.pendulum_inertia_kgm2);
  EXPECT_NEAR(plant.state()[3], 0.0, 1e-12);
  // reset() clears the load: the plant at rest upright stays there.
  plant.set_disturbances(std::array<double, 1>{1.0});
  plant.reset(std::array<double, 4>{0.0, 0.0, 0.0, 0.0});
  for (int k = 0; k < 100; ++k) plant.step(kDt);
  EXPECT_EQ(plant.state()[1], 0.0);
}

TEST(RwpDisturbance, ANonFiniteLoadIsIgnored) {
  auto plant = test::make_rwp(test::frictionless_params(), {0.0, 0.0, 0.0, 0.0});
  plant.set_disturbances(std::array<double, 1>{std::nan("")});
  plant.step(kDt);
  EXPECT_EQ(plant.state()[1], 0.0);
}

CartPendulumParams frictionless_coasting_cart() {
  CartPendulumParams p;
  p.drive = CartPendulumParams::Drive::kDcMotor;
  p.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;  // no motor force
  p.cart_friction_Ns_m = 0.0;
  p.pivot_friction_Nms = 0.0;
  p.pendulum_restitution = 1.0;
  p.rod_mass_kg = 0.05;
  return p;
}

TEST(CartDisturbance, TheMotorDriveHasACartForceAndAPendulumTorqueTheServoOnlyTheTorque) {
  CartPendulum motor{frictionless_coasting_cart()};
  ASSERT_EQ(motor.disturbance_names().size(), 2u);
  EXPECT_EQ(motor.disturbance_names()[0], "cart_force_N");
  EXPECT_EQ(motor.disturbance_names()[1], "pendulum_torque_Nm");
  CartPendulum servo{CartPendulumParams{}};
  ASSERT_EQ(servo.disturbance_names().size(), 1u);
  EXPECT_EQ(servo.disturbance_names()[0], "pendulum_torque_Nm");
}

// A force F on the cart changes the horizontal momentum by F t, a torque tau on the pendulum
// (a couple) not at all; both do their work on the energy: E - E0 = F dx + tau dtheta. The
// pendulum bounces on its (elastic, internal) stops meanwhile.
TEST(CartDisturbance, ForceAndTorqueChangeMomentumAndEnergyAsTheyShould) {
  CartPendulum plant{frictionless_coasting_cart()};
  plant.reset(std::array<double, 4>{0.0, 0.0, 0.05, 0.0});
  plant.set_actuators(std::array<double, 1>{0.0});
  const double force_N = 0.3, torque_Nm = -0.01;
  plant.set_disturbances(std::array<double, 2>{force_N, torque_Nm});
  const double e0 = plant.total_energy_J(), p0 = plant.horizontal_momentum_Ns();
  const double x0 = plant.state()[0], theta0 = plant.state()[2];
  double worst_p = 0, worst_e = 0;
  for (int k = 1; k <= 5000; ++k) {  // 0.5 s: the cart stays inside its travel
    plant.step(kDt);
    worst_p = std::max(worst_p, std::abs(plant.horizontal_momentum_Ns() - p0 - force_N * k * kDt));
    const double work = force_N * (plant.state()[0] - x0) + torque_Nm * (plant.state()[2] - theta0);
    worst_e = std::max(worst_e, std::abs(plant.total_energy_J() - e0 - work));
  }
  EXPECT_LT(std::abs(plant.state()[0]), plant.params().travel_limit_m);
  // The stops are located to a tolerance (CartPendulumInvariants allows 1e-6 relative).
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_e, 1e-6);
  std::printf("cart: |p - p0 - F t| %.3g N s, |E - E0 - W| %.3g J over 0.5 s (%llu impacts)\n",
              worst_p, worst_e, static_cast<unsigned long long>(plant.impact_count()));
}

// A torque on the body about the axle works on the pitch alone: the wheel's momentum (conjugate
// to the cyclic wheel angle) stays what it was, and E - E0 = tau (psi - psi0). Motors coasting,
// so nothing else acts; the body swings through (no floor).
TEST(RobotDisturbance, ABodyTorqueWorksOnThePitchAndLeavesTheWheelMomentum) {
  TwoWheeledRobotParams p;
  p.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;
  p.motor.inductance_H = 0.0;
  TwoWheeledRobot robot{p};
  ASSERT_EQ(robot.disturbance_names().size(), 1u);
  EXPECT_EQ(robot.disturbance_names()[0], "body_torque_Nm");
  robot.reset(std::array<double, 6>{0.0, 0.2, 0.5, 0.0, 0.0, 1.0});
  robot.set_actuators(std::array<double, 2>{0.0, 0.0});
  const double tau_Nm = 0.05;
  robot.set_disturbances(std::array<double, 1>{tau_Nm});
  const double e0 = robot.total_energy_J(), p0 = robot.wheel_momentum_Nms();
  const double psi0 = robot.state()[TwoWheeledRobot::kPsi];
  double worst_e = 0, worst_p = 0;
  for (int k = 0; k < 30000; ++k) {
    robot.step(kDt);
    const double work = tau_Nm * (robot.state()[TwoWheeledRobot::kPsi] - psi0);
    worst_e = std::max(worst_e, std::abs(robot.total_energy_J() - e0 - work) / std::abs(e0));
    worst_p = std::max(worst_p, std::abs(robot.wheel_momentum_Nms() - p0) / std::abs(p0));
  }
  EXPECT_GT(std::abs(robot.state()[TwoWheeledRobot::kPsi] - psi0), 1.0);
  EXPECT_LT(worst_e, 1e-6);
  EXPECT_LT(worst_p, 1e-6);
  std::printf("robot: relative |E - E0 - W| %.2e, wheel momentum %.2e over 3 s\n", worst_e,
              worst_p);
}

}  // namespace
}  // namespace hil::plant
