// Bytronics cart-pendulum: invariants, end stops, the manufacturer's transfer functions.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>

#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/cart_pendulum_config.hpp"

namespace hil::plant {
namespace {

constexpr double kDt = 1e-4;

CartPendulumParams frictionless_motor_drive() {
  CartPendulumParams p;
  p.drive = CartPendulumParams::Drive::kDcMotor;
  p.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;  // no motor force at all
  p.cart_friction_Ns_m = 0.0;
  p.pivot_friction_Nms = 0.0;
  p.pendulum_restitution = 1.0;  // elastic stops conserve energy too
  p.cart_restitution = 1.0;
  p.rod_mass_kg = 0.05;  // a physical pendulum, not only a point mass
  return p;
}

TEST(CartPendulumInvariants, EnergyAndMomentumConservedOver10sWithElasticStops) {
  CartPendulum plant{frictionless_motor_drive()};
  // Released at 0.1 rad with the cart at rest: falls onto the 30 deg stop and bounces on it.
  plant.reset(std::array<double, 4>{0.0, 0.0, 0.1, 0.0});
  plant.set_actuators(std::array<double, 1>{0.0});
  const double e0 = plant.total_energy_J();
  const double p0_scale = plant.params().pendulum_mass_kg() * 2.0;  // m * typical speed
  double max_energy_error = 0.0, max_momentum_error = 0.0;
  for (int k = 0; k < 100000; ++k) {
    plant.step(kDt);
    max_energy_error =
        std::max(max_energy_error, std::abs(plant.total_energy_J() - e0) / std::abs(e0));
    max_momentum_error =
        std::max(max_momentum_error, std::abs(plant.horizontal_momentum_Ns()) / p0_scale);
  }
  std::printf("cart-pendulum: %llu impacts, max relative energy drift %.2e, momentum %.2e\n",
              static_cast<unsigned long long>(plant.impact_count()), max_energy_error,
              max_momentum_error);
  EXPECT_GT(plant.impact_count(), 10U);  // the stops were really exercised
  EXPECT_LT(max_energy_error, 1e-6);
  EXPECT_LT(max_momentum_error, 1e-6);
}

TEST(CartPendulumStops, PendulumStopReturnsSpeedTimesRestitution) {
  for (const double e : {0.0, 0.3, 0.8, 1.0}) {
    CartPendulumParams p;
    p.gravity_m_s2 = 0.0;  // constant speed into the stop
    p.pendulum_restitution = e;
    p.rest_speed = 1e-9;
    CartPendulum plant{p};
    const double v = 1.5;
    plant.reset(std::array<double, 4>{0.0, 0.0, p.angle_limit_rad - 0.5 * v * kDt, v});
    plant.step(kDt);  // the impact happens half way through the step
    EXPECT_NEAR(plant.state()[CartPendulum::kThetaDot], -e * v, 1e-12) << e;
    EXPECT_NEAR(plant.state()[CartPendulum::kTheta], p.angle_limit_rad - 0.5 * e * v * kDt, 1e-12)
        << e;
    EXPECT_EQ(plant.impact_count(), 1U);
  }
}

TEST(CartPendulumStops, CartTravelStopReturnsSpeedTimesRestitution) {
  CartPendulumParams p = frictionless_motor_drive();
  p.cart_restitution = 0.6;
  p.gravity_m_s2 = 0.0;
  CartPendulum plant{p};
  const double v = 0.8;
  // Pendulum upright and at rest relative to the cart: cos(theta) = 1 couples it fully.
  plant.reset(std::array<double, 4>{p.travel_limit_m - 0.25 * v * kDt, v, 0.0, 0.0});
  plant.step(kDt);
  EXPECT_NEAR(plant.state()[CartPendulum::kXDot], -0.6 * v, 1e-6);
  EXPECT_LE(plant.state()[CartPendulum::kX], p.travel_limit_m);
}

TEST(CartPendulumStops, SlowImpactsComeToRestOnTheStop) {
  CartPendulumParams p;
  p.pendulum_restitution = 0.5;
  CartPendulum plant{p};
  plant.reset(std::array<double, 4>{0.0, 0.0, 0.05, 0.0});
  for (int k = 0; k < 30000; ++k) plant.step(kDt);  // 3 s: falls, bounces, settles
  EXPECT_EQ(plant.pendulum_held(), 1);
  EXPECT_DOUBLE_EQ(plant.state()[CartPendulum::kTheta], p.angle_limit_rad);
  EXPECT_EQ(plant.state()[CartPendulum::kThetaDot], 0.0);
  // A push of the cart towards +x tips the pendulum back off the stop.
  plant.set_actuators(std::array<double, 1>{1.0});
  for (int k = 0; k < 2000; ++k) plant.step(kDt);
  EXPECT_EQ(plant.pendulum_held(), 0);
  EXPECT_LT(plant.state()[CartPendulum::kTheta], p.angle_limit_rad);
}

// The limit switches (sensor channel end_stop_switches): closed in the zone before a stop, on
// it, and for the one step in which a fast bounce touched it and left the zone again.
int32_t switches(const CartPendulum& plant) {
  std::array<int32_t, CartPendulum::kSensorCount> s{};
  plant.read_sensors(s);
  return s[CartPendulum::kEndStopSwitches];
}

TEST(CartPendulumStops, LimitSwitchesCloseNearTheStopsAndOnABounce) {
  CartPendulumParams p;
  p.gravity_m_s2 = 0.0;
  p.rest_speed = 1e-9;
  p.pendulum_restitution = 1.0;
  CartPendulum plant{p};
  plant.reset(std::array<double, 4>{0.0, 0.0, 0.1, 0.0});
  EXPECT_EQ(switches(plant), 0);
  // In each zone (just inside it), and just outside it.
  const double zone_rad = p.pendulum_switch_zone_rad;
  plant.reset(std::array<double, 4>{0.0, 0.0, -(p.angle_limit_rad - 0.9 * zone_rad), 0.0});
  EXPECT_EQ(switches(plant), int32_t{CartPendulum::kPendulumNegativeStop});
  plant.reset(std::array<double, 4>{0.0, 0.0, p.angle_limit_rad - 1.1 * zone_rad, 0.0});
  EXPECT_EQ(switches(plant), 0);
  plant.reset(std::array<double, 4>{p.travel_limit_m - 0.5 * p.cart_switch_zone_m, 0.0, 0.0, 0.0});
  EXPECT_EQ(switches(plant), int32_t{CartPendulum::kCartPositiveStop});
  plant.reset(std::array<double, 4>{-p.travel_limit_m, 0.0, 0.0, 0.0});
  EXPECT_EQ(switches(plant), int32_t{CartPendulum::kCartNegativeStop});
  // A fast elastic bounce off the +theta stop within one 10 ms step: before the step and after it
  // the pendulum is outside the zone, yet the switch reports the touch for that step only.
  const double v = 4.0, dt = 0.01;
  plant.reset(std::array<double, 4>{0.0, 0.0, p.angle_limit_rad - 0.4 * v * dt, v});
  EXPECT_EQ(switches(plant), 0);
  plant.step(dt);
  EXPECT_EQ(plant.impact_count(), 1U);
  EXPECT_LT(plant.state()[CartPendulum::kTheta], p.angle_limit_rad - zone_rad);
  EXPECT_EQ(switches(plant), int32_t{CartPendulum::kPendulumPositiveStop});
  plant.step(dt);
  EXPECT_EQ(switches(plant), 0);
}

TEST(CartPendulumServo, CartFollowsTheManufacturersPositionLoop) {
  // G(s) = 1 / (1 + 0.023 s + 0.00027 s^2): the unit-step response at t has a closed form.
  CartPendulumParams p;
  p.angle_limit_rad = 1.5;
  CartPendulum plant{p};
  plant.reset(std::array<double, 4>{0.0, 0.0, 0.0, 0.0});
  plant.set_actuators(std::array<double, 1>{0.4});  // x_ref = 0.1 m
  for (int k = 0; k < 500; ++k) plant.step(kDt);    // 50 ms
  const double wn = std::sqrt(1.0 / 0.00027);
  const double zeta = 0.023 * wn / 2.0;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double t = 0.05;
  const double step =
      1.0 - std::exp(-zeta * wn * t) *
                (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
  EXPECT_NEAR(plant.state()[CartPendulum::kX], 0.1 * step, 1e-9);
}

TEST(CartPendulumServo, PointMassPendulumHasTheInvertedTransferFunctionPoles) {
  // Gp(s) = 1 / (1 - 0.0264 s^2): theta grows as exp(6.155 t) for small angles with the cart held.
  CartPendulumParams p;
  CartPendulum plant{p};
  const double a = 1.0 / std::sqrt(0.0264);
  EXPECT_NEAR(plant.params().length_m / plant.params().gravity_m_s2, 0.0264, 1e-6);
  // Start on the unstable eigenvector: theta = 1e-5, theta_dot = a 1e-5.
  plant.reset(std::array<double, 4>{0.0, 0.0, 1e-5, a * 1e-5});
  for (int k = 0; k < 5000; ++k) plant.step(kDt);
  EXPECT_NEAR(plant.state()[CartPendulum::kTheta] / (1e-5 * std::exp(a * 0.5)), 1.0, 1e-4);
}

TEST(CartPendulumSensors, PotentiometersGiveAdcCodes) {
  CartPendulum plant{CartPendulumParams{}};
  plant.reset(std::array<double, 4>{0.1, 0.0, -0.2, 0.0});
  std::array<int32_t, 2> codes{};
  plant.read_sensors(codes);
  EXPECT_EQ(codes[0], std::lround((0.1 + 0.3) / 0.6 * 4095));
  EXPECT_EQ(codes[1], std::lround((-0.2 + 0.6) / 1.2 * 4095));
}

TEST(CartPendulumConfig, PresetsLoadAndBadValuesNameTheKey) {
  const std::filesystem::path dir = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";
  const auto servo = load_cart_pendulum_params(dir / "cart_pendulum.toml");
  EXPECT_EQ(servo.drive, CartPendulumParams::Drive::kServo);
  const auto motor = load_cart_pendulum_params(dir / "cart_pendulum_dc_motor.toml");
  EXPECT_EQ(motor.drive, CartPendulumParams::Drive::kDcMotor);
  const auto bad = std::filesystem::temp_directory_path() / "hil_cart_bad.toml";
  {
    std::ofstream out(bad);
    out << "[pendulum]\nrestitution = 1.5\n";
  }
  try {
    load_cart_pendulum_params(bad);
    FAIL() << "accepted restitution 1.5";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              bad.string() + ": pendulum.restitution = 1.5: out of range; allowed [0, 1]");
  }
  {
    std::ofstream out(bad);
    out << "[drive]\nmode = \"belt\"\n";
  }
  try {
    load_cart_pendulum_params(bad);
    FAIL() << "accepted mode belt";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), bad.string() +
                                         ": drive.mode = \"belt\": unknown value; allowed "
                                         "\"servo\" | \"dc_motor\"");
  }
  std::filesystem::remove(bad);
}

// A valid preset must build (issue 15, found by fuzzing): with an inductance the motor current is a
// fifth state, and the constructor's reset from the preset's 4-entry initial state threw
// "state has 4 entries; allowed exactly 5" after the loader had accepted the file.
TEST(CartPendulumConfig, DcMotorWithInductanceBuildsAndRunsFromItsPreset) {
  const std::filesystem::path dir = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";
  std::ifstream in(dir / "cart_pendulum_dc_motor.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "inductance_H = 0.0";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "inductance_H = 2");
  const auto path = std::filesystem::temp_directory_path() / "hil_cart_inductance.toml";
  {
    std::ofstream out(path);
    out << text;
  }
  const auto params = load_cart_pendulum_params(path);
  std::filesystem::remove(path);
  CartPendulum plant(params);
  ASSERT_EQ(plant.state().size(), 5u);
  EXPECT_EQ(plant.state()[4], 0.0) << "the current starts at 0 A";
  const std::array<double, 1> duty = {0.5};
  plant.set_actuators(duty);
  for (int i = 0; i < 1000; ++i) plant.step(1e-4);
  EXPECT_GT(std::abs(plant.state()[4]), 0.0) << "a duty drives a current through the winding";
  EXPECT_TRUE(std::isfinite(plant.state()[0]));
  // The full state is accepted too; a wrong length still names the allowed ones.
  const std::array<double, 5> full = {0.0, 0.0, 0.05, 0.0, 0.1};
  EXPECT_NO_THROW(plant.reset(full));
  const std::array<double, 3> three = {0.0, 0.0, 0.0};
  EXPECT_THROW(plant.reset(three), std::invalid_argument);
}

}  // namespace
}  // namespace hil::plant
