// ReactionWheelPendulum as a Plant: declared sizes, reset, time keeping, sign conventions.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "rwp_test_support.hpp"

namespace hil::plant {
namespace {

TEST(RwpPlant, DeclaresItsSignals) {
  const ReactionWheelPendulum plant{RwpParams{}};
  const Plant& p = plant;
  EXPECT_EQ(p.name(), "rwp");
  ASSERT_EQ(p.state_names().size(), 4U);
  EXPECT_EQ(p.state_names()[0], "theta_rad");
  EXPECT_EQ(p.state_names()[1], "theta_dot_rad_s");
  EXPECT_EQ(p.state_names()[2], "wheel_angle_rad");
  EXPECT_EQ(p.state_names()[3], "wheel_speed_rad_s");
  EXPECT_EQ(p.state().size(), 4U);
  EXPECT_EQ(p.actuator_count(), 1U);
  EXPECT_EQ(p.sensor_count(), 2U);
  EXPECT_DOUBLE_EQ(p.nominal_step_s(), 1e-4);
}

TEST(RwpPlant, StartsAtTheConfiguredInitialState) {
  RwpParams params;
  params.initial_state = {0.0872665, 0.1, 0.2, 0.3};
  const ReactionWheelPendulum plant{params};
  const auto x = plant.state();
  EXPECT_EQ(std::vector<double>(x.begin(), x.end()),
            (std::vector<double>{0.0872665, 0.1, 0.2, 0.3}));
  EXPECT_EQ(plant.time_s(), 0.0);
}

TEST(RwpPlant, ResetRejectsWrongSizeAndNonFinite) {
  ReactionWheelPendulum plant{RwpParams{}};
  const std::array<double, 3> three{0, 0, 0};
  const std::array<double, 5> five{0, 0, 0, 0, 0};
  EXPECT_THROW(plant.reset(three), std::invalid_argument);
  EXPECT_THROW(plant.reset(five), std::invalid_argument);
  const std::array<double, 4> nan{0, std::numeric_limits<double>::quiet_NaN(), 0, 0};
  EXPECT_THROW(plant.reset(nan), std::invalid_argument);
  try {
    plant.reset(three);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exactly 4"), std::string::npos) << e.what();
  }
}

TEST(RwpPlant, ResetClearsTimeAndDuty) {
  ReactionWheelPendulum plant{RwpParams{}};
  plant.set_actuators(std::array<double, 1>{0.5});
  for (int k = 0; k < 10; ++k) plant.step(1e-4);
  plant.reset(std::array<double, 4>{0.1, 0, 0, 0});
  EXPECT_EQ(plant.time_s(), 0.0);
  EXPECT_EQ(plant.h_bridge().duty(), 0.0);
  EXPECT_EQ(plant.state()[0], 0.1);
}

TEST(RwpPlant, IgnoresBadStepsAndEmptyActuatorSpans) {
  ReactionWheelPendulum plant{RwpParams{}};
  plant.reset(std::array<double, 4>{0.1, 0, 0, 0});
  plant.set_actuators(std::array<double, 1>{0.3});
  plant.set_actuators(std::span<const double>{});
  EXPECT_EQ(plant.h_bridge().duty(), 0.3);
  plant.step(0.0);
  plant.step(-1e-4);
  plant.step(std::numeric_limits<double>::quiet_NaN());
  plant.step(std::numeric_limits<double>::infinity());
  EXPECT_EQ(plant.time_s(), 0.0);
  EXPECT_EQ(plant.state()[0], 0.1);
}

TEST(RwpPlant, UprightAtRestStaysPut) {
  ReactionWheelPendulum plant{RwpParams{}};
  plant.reset(std::array<double, 4>{0, 0, 0, 0});
  for (int k = 0; k < 1000; ++k) plant.step(1e-4);
  for (const double v : plant.state()) EXPECT_EQ(v, 0.0);
}

TEST(RwpPlant, TimeAccumulatesWithoutDrift) {
  ReactionWheelPendulum plant{test::frictionless_params()};
  plant.reset(std::array<double, 4>{std::numbers::pi, 0, 0, 0});  // hanging at rest: cheap, stable
  for (int k = 0; k < 1000000; ++k) plant.step(1e-4);
  EXPECT_NEAR(plant.time_s(), 100.0, 1e-11);
}

TEST(RwpPlant, SignConventions) {
  // Gravity pushes theta further in the direction it already leans.
  ReactionWheelPendulum falling{RwpParams{}};
  falling.reset(std::array<double, 4>{0.01, 0, 0, 0});
  for (int k = 0; k < 1000; ++k) falling.step(1e-4);
  EXPECT_GT(falling.state()[0], 0.01);
  EXPECT_GT(falling.gravity_torque_Nm(), 0.0);

  // Positive duty spins the wheel positive and, by reaction, the body negative.
  ReactionWheelPendulum driven{RwpParams{}};
  driven.reset(std::array<double, 4>{0, 0, 0, 0});
  driven.set_actuators(std::array<double, 1>{0.5});
  EXPECT_GT(driven.motor_current_A(), 0.0);
  EXPECT_GT(driven.motor_torque_Nm(), 0.0);
  for (int k = 0; k < 100; ++k) driven.step(1e-4);
  EXPECT_GT(driven.state()[3], 0.0);
  EXPECT_LT(driven.state()[1], 0.0);
}

TEST(RwpPlant, BalanceAngleIsThetaWrapped) {
  ReactionWheelPendulum plant{RwpParams{}};
  plant.reset(std::array<double, 4>{0.2, 0, 0, 0});
  EXPECT_DOUBLE_EQ(plant.theta_wrapped_rad(), 0.2);
  plant.reset(std::array<double, 4>{2.0 * std::numbers::pi - 0.2, 0, 0, 0});
  EXPECT_NEAR(plant.theta_wrapped_rad(), -0.2, 1e-12);
  plant.reset(std::array<double, 4>{-4.0 * std::numbers::pi + 0.3, 0, 0, 0});
  EXPECT_NEAR(plant.theta_wrapped_rad(), 0.3, 1e-12);
}

TEST(RwpPlant, ConstructorValidatesParameters) {
  RwpParams params;
  params.armature_resistance_ohm = -3.0;
  try {
    ReactionWheelPendulum plant{params};
    FAIL() << "negative resistance accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "RwpParams: motor.armature_resistance_ohm = -3: out of range; allowed (0, 10000]");
  }
  params = RwpParams{};
  params.wheel_inertia_kgm2 = 0.0;
  EXPECT_THROW(ReactionWheelPendulum{params}, std::invalid_argument);
  params = RwpParams{};
  params.rate_hz = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ReactionWheelPendulum{params}, std::invalid_argument);
}

}  // namespace
}  // namespace hil::plant
