// A scenario's parameter changes (Plant::parameters / set_parameters) as physics: a payload at the
// pendulum's centre of mass changes the hanging pendulum's period as the pendulum formula with
// the parameters computed here says, and leaves a frictionless pendulum's energy conserved; a
// battery sag scales what the motor receives and what the battery ADC reads; friction enters
// linearly with its sign. NaN and reset() restore the preset's values.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/two_wheeled_robot.hpp"
#include "rwp_test_support.hpp"

namespace hil::plant {
namespace {

constexpr double kDt = 1e-4;  // 10 kHz
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(RwpParameterChange, DeclaresSupplyFrictionAndPayloadWithRanges) {
  ReactionWheelPendulum plant{RwpParams{}};
  ASSERT_EQ(plant.parameters().size(), 3u);
  EXPECT_EQ(plant.parameters()[0].name, "supply_V");
  EXPECT_EQ(plant.parameters()[1].name, "pivot_friction_Nms");
  EXPECT_EQ(plant.parameters()[2].name, "payload_kg");
  for (const auto& p : plant.parameters()) EXPECT_LT(p.min, p.max) << p.name;
}

// Hanging down, small swings: T = 2 pi sqrt(J / K) with J = J_p + m d^2 and K = (M + m) g d. The
// period is measured from the zero crossings of theta - pi over ten swings (motor coasting, no
// friction: the wheel spins freely and does not couple).
double hanging_period_s(double payload_kg) {
  RwpParams params = test::frictionless_params();
  params.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;
  auto plant = test::make_rwp(params, {std::numbers::pi + 0.01, 0.0, 0.0, 0.0});
  plant.set_actuators(std::array<double, 1>{0.0});
  plant.set_parameters(std::array<double, 3>{kNaN, kNaN, payload_kg});
  double first = -1, last = -1, previous = plant.state()[0] - std::numbers::pi;
  int crossings = 0;
  for (int k = 1; k < 200000 && crossings < 21; ++k) {
    plant.step(kDt);
    const double now = plant.state()[0] - std::numbers::pi;
    if (previous < 0 && now >= 0) {  // upward crossing, interpolated inside the step
      const double t = (k - 1 + previous / (previous - now)) * kDt;
      if (first < 0) first = t;
      last = t;
      ++crossings;
    }
    previous = now;
  }
  EXPECT_GE(crossings, 11);
  return (last - first) / (crossings - 1);
}

TEST(RwpParameterChange, APayloadChangesThePeriodAsThePendulumFormulaSays) {
  const RwpParams p = test::frictionless_params();
  const double g = p.gravity_m_s2, d = p.com_distance_m;
  for (const double payload_kg : {0.0, 0.1, 0.5}) {
    const double inertia = p.pendulum_inertia_kgm2 + payload_kg * d * d;
    const double stiffness = (p.total_mass_kg() + payload_kg) * g * d;
    const double want_s = 2 * std::numbers::pi * std::sqrt(inertia / stiffness);
    const double got_s = hanging_period_s(payload_kg);
    // Small-angle period: the 0.01 rad amplitude adds (1 + a^2/16), 6e-6 relative.
    EXPECT_NEAR(got_s / want_s, 1.0, 2e-5) << "payload " << payload_kg << " kg";
    std::printf("rwp payload %.1f kg: period %.6f s, formula %.6f s\n", payload_kg, got_s, want_s);
  }
}

TEST(RwpParameterChange, WithAPayloadAFrictionlessPendulumKeepsItsEnergy) {
  RwpParams params = test::frictionless_params();
  params.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;
  auto plant = test::make_rwp(params, {0.3, 0.5, 0.0, 10.0});
  plant.set_actuators(std::array<double, 1>{0.0});
  plant.set_parameters(std::array<double, 3>{kNaN, kNaN, 0.2});
  const double e0 = plant.total_energy_J();
  double worst = 0;
  for (int k = 0; k < 30000; ++k) {
    plant.step(kDt);
    worst = std::max(worst, std::abs(plant.total_energy_J() - e0));
  }
  EXPECT_LT(worst, 1e-9);
}

// At rest with full duty, the wheel's acceleration is K_t n V / (R J_w): proportional to the
// supply (no back-emf yet, no friction).
TEST(RwpParameterChange, ABatterySagScalesTheMotorsDriveAndNaNRestoresThePreset) {
  const RwpParams params = test::frictionless_params();
  auto plant = test::make_rwp(params, {0.0, 0.0, 0.0, 0.0});
  const std::array<double, 4> x{0.0, 0.0, 0.0, 0.0};
  const std::array<double, 1> full{1.0};
  const auto wheel_accel = [&] {
    std::array<double, 4> dx{};
    EXPECT_TRUE(plant.evaluate_derivative(x, full, dx));
    return dx[3];
  };
  const double nominal = wheel_accel();
  ASSERT_NE(nominal, 0.0);
  plant.set_parameters(std::array<double, 1>{params.hbridge.supply_V / 2});
  EXPECT_NEAR(wheel_accel() / nominal, 0.5, 1e-12);
  plant.set_parameters(std::array<double, 1>{kNaN});
  EXPECT_DOUBLE_EQ(wheel_accel(), nominal);
  plant.set_parameters(std::array<double, 1>{0.0});  // a dead battery
  EXPECT_EQ(wheel_accel(), 0.0);
  plant.reset(std::array<double, 4>{0.0, 0.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(wheel_accel(), nominal);
}

// The pendulum row is J_o theta_ddot = ... - b theta_dot (servo drive: the cart's motion is
// prescribed), so theta_ddot is linear in b and more friction brakes the swing.
TEST(CartParameterChange, PivotFrictionEntersLinearlyAndBrakes) {
  CartPendulum cart{CartPendulumParams{}};
  ASSERT_EQ(cart.parameters().size(), 1u) << "servo drive: the pivot friction only";
  EXPECT_EQ(cart.parameters()[0].name, "pivot_friction_Nms");
  const std::array<double, 4> x{0.0, 0.0, 0.1, 1.0};  // x, x_dot, theta, theta_dot
  const std::array<double, 1> duty{0.0};
  const auto theta_ddot = [&](double friction_Nms) {
    cart.set_parameters(std::array<double, 1>{friction_Nms});
    std::array<double, 4> dx{};
    EXPECT_TRUE(cart.evaluate_derivative(x, duty, dx));
    return dx[3];
  };
  const double a0 = theta_ddot(0.0), a1 = theta_ddot(0.01), a2 = theta_ddot(0.02);
  EXPECT_LT(a1, a0);
  EXPECT_NEAR(a2 - a1, a1 - a0, 1e-12);
  cart.set_parameters(std::array<double, 1>{kNaN});
  std::array<double, 4> dx{};
  ASSERT_TRUE(cart.evaluate_derivative(x, duty, dx));
  const double b_preset = CartPendulumParams{}.pivot_friction_Nms;
  EXPECT_NEAR(dx[3], a0 + (a1 - a0) * b_preset / 0.01, 1e-9);
}

TEST(CartParameterChange, TheMotorDriveAlsoHasTheSupplyAndTheCartFriction) {
  CartPendulumParams p;
  p.drive = CartPendulumParams::Drive::kDcMotor;
  CartPendulum cart{p};
  ASSERT_EQ(cart.parameters().size(), 3u);
  EXPECT_EQ(cart.parameters()[1].name, "supply_V");
  EXPECT_EQ(cart.parameters()[2].name, "cart_friction_Ns_m");
}

// The battery feeds both bridges and the battery ADC: a sag is what the motors receive and what
// the firmware reads.
TEST(RobotParameterChange, ABatterySagReachesTheBridgesAndTheBatteryAdc) {
  TwoWheeledRobotParams p;
  p.battery_adc.noise_std = 0.0;
  TwoWheeledRobot robot{p};
  ASSERT_EQ(robot.parameters().size(), 1u);
  EXPECT_EQ(robot.parameters()[0].name, "supply_V");
  robot.set_actuators(std::array<double, 2>{1.0, 1.0});
  // At rest upright, full duty: dx/dt is the motors' drive alone (the currents' rise, or with no
  // inductance the accelerations), proportional to the battery.
  const std::vector<double> x(robot.state().size(), 0.0);
  const std::array<double, 2> full{1.0, 1.0};
  const auto drive = [&] {
    std::vector<double> dx(x.size());
    EXPECT_TRUE(robot.evaluate_derivative(x, full, dx));
    return dx;
  };
  const auto battery_code = [&] {
    robot.step(kDt);
    std::array<int32_t, TwoWheeledRobot::kSensorCount> codes{};
    robot.read_sensors(codes);
    return codes[TwoWheeledRobot::kBatteryAdc];
  };
  const std::vector<double> nominal = drive();
  const int32_t nominal_code = battery_code();
  robot.set_parameters(std::array<double, 1>{0.75 * p.hbridge.supply_V});
  const std::vector<double> sagged = drive();
  int driven = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(sagged[i], 0.75 * nominal[i], 1e-9 * std::abs(nominal[i])) << "dx[" << i << "]";
    driven += nominal[i] != 0.0 ? 1 : 0;
  }
  EXPECT_GE(driven, 2) << "both motors must be driven";
  EXPECT_NEAR(battery_code(), 0.75 * nominal_code, 1.0);
  robot.set_parameters(std::array<double, 1>{kNaN});
  EXPECT_EQ(battery_code(), nominal_code);
}

}  // namespace
}  // namespace hil::plant
