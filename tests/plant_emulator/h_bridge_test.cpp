#include "hil/plant/h_bridge.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "hil/plant/reaction_wheel_pendulum.hpp"

namespace hil::plant {
namespace {

using ZeroDutyMode = HBridgeParams::ZeroDutyMode;

TEST(HBridge, VoltageIsSupplyTimesDuty) {
  HBridge bridge;
  EXPECT_DOUBLE_EQ(bridge.set_duty(0.5), 0.5);
  EXPECT_DOUBLE_EQ(bridge.voltage_V(), 12.0);
  bridge.set_duty(-0.25);
  EXPECT_DOUBLE_EQ(bridge.voltage_V(), -6.0);
}

TEST(HBridge, SaturatesAtSupply) {
  HBridge bridge;
  EXPECT_DOUBLE_EQ(bridge.set_duty(2.0), 1.0);
  EXPECT_DOUBLE_EQ(bridge.voltage_V(), 24.0);
  EXPECT_DOUBLE_EQ(bridge.set_duty(-5.0), -1.0);
  EXPECT_DOUBLE_EQ(bridge.voltage_V(), -24.0);
  bridge.set_duty(std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(bridge.voltage_V(), 24.0);
}

TEST(HBridge, SaturatesAtMaxDuty) {
  HBridge bridge{HBridgeParams{12.0, 0.9, ZeroDutyMode::kBrake}};
  EXPECT_DOUBLE_EQ(bridge.set_duty(1.0), 0.9);
  EXPECT_DOUBLE_EQ(bridge.voltage_V(), 12.0 * 0.9);
  bridge.set_duty(-0.95);
  EXPECT_DOUBLE_EQ(bridge.voltage_V(), -12.0 * 0.9);
}

TEST(HBridge, NanDutyIsOff) {
  HBridge bridge;
  bridge.set_duty(0.8);
  EXPECT_DOUBLE_EQ(bridge.set_duty(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_DOUBLE_EQ(bridge.voltage_V(), 0.0);
}

TEST(HBridge, CoastOpensTheCircuitOnlyAtZeroDuty) {
  HBridge coast{HBridgeParams{24.0, 1.0, ZeroDutyMode::kCoast}};
  coast.set_duty(0.0);
  EXPECT_TRUE(coast.open_circuit());
  coast.set_duty(0.01);
  EXPECT_FALSE(coast.open_circuit());

  HBridge brake{HBridgeParams{24.0, 1.0, ZeroDutyMode::kBrake}};
  brake.set_duty(0.0);
  EXPECT_FALSE(brake.open_circuit());
  EXPECT_DOUBLE_EQ(brake.voltage_V(), 0.0);
}

TEST(HBridge, RejectsBadParams) {
  EXPECT_THROW(HBridge(HBridgeParams{0.0, 1.0, ZeroDutyMode::kBrake}), std::invalid_argument);
  EXPECT_THROW(HBridge(HBridgeParams{24.0, 1.5, ZeroDutyMode::kBrake}), std::invalid_argument);
  EXPECT_THROW(HBridge(HBridgeParams{24.0, std::nan(""), ZeroDutyMode::kBrake}),
               std::invalid_argument);
}

// At zero duty, brake shorts the motor so the back-emf drives a braking current through R_a;
// coast leaves the terminals open and the wheel spins on (no friction here).
TEST(HBridge, BrakeSlowsTheWheelCoastDoesNot) {
  RwpParams params;
  params.pivot_friction_Nms = 0.0;
  params.motor_friction_Nms = 0.0;
  const std::array<double, 4> hanging_spinning{std::numbers::pi, 0.0, 0.0,
                                               5.0};  // hanging: stays put

  params.hbridge.zero_mode = ZeroDutyMode::kBrake;
  ReactionWheelPendulum braked{params};
  braked.reset(hanging_spinning);
  const double motor_speed = 5.0;  // relative to the (still) body
  EXPECT_NEAR(
      braked.motor_current_A(),
      -params.gear_ratio * params.back_emf_V_s * motor_speed / params.armature_resistance_ohm,
      1e-12);

  params.hbridge.zero_mode = ZeroDutyMode::kCoast;
  ReactionWheelPendulum coasting{params};
  coasting.reset(hanging_spinning);
  EXPECT_EQ(coasting.motor_current_A(), 0.0);

  for (int k = 0; k < 5000; ++k) {
    braked.step(1e-4);
    coasting.step(1e-4);
  }
  const double braked_rel = braked.wheel_speed_relative_rad_s();
  const double coasting_rel = coasting.wheel_speed_relative_rad_s();
  EXPECT_LT(std::abs(braked_rel), 0.5 * 5.0);  // time constant ~ J_w R_a / (n^2 K_t K_v) ~ 0.2 s
  EXPECT_NEAR(coasting_rel, 5.0, 1e-9);
}

}  // namespace
}  // namespace hil::plant
