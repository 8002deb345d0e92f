// Backlash between the RWP's gearbox output and its wheel.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "hil/plant/reaction_wheel_pendulum.hpp"

namespace hil::plant {
namespace {

constexpr double kDt = 1e-4;

RwpParams with_backlash() {
  RwpParams p;
  p.backlash.dead_band_rad = 0.02;
  p.backlash.contact_stiffness_Nm_rad = 200.0;
  p.motor_side_inertia_kgm2 = 2e-4;  // n^2 J_rotor of a 2842 through 14:1, order of magnitude
  return p;
}

TEST(RwpBacklash, AddsTheGearboxOutputAsTwoStates) {
  ReactionWheelPendulum plant{with_backlash()};
  EXPECT_TRUE(plant.has_backlash());
  EXPECT_EQ(plant.state().size(), 6U);
  EXPECT_EQ(plant.state_names()[4], "motor_side_angle_rad");
  ReactionWheelPendulum rigid{RwpParams{}};
  EXPECT_EQ(rigid.state().size(), 4U);
  RwpParams bad = with_backlash();
  bad.motor_side_inertia_kgm2 = 0.0;
  EXPECT_THROW(ReactionWheelPendulum{bad}, std::invalid_argument);
}

TEST(RwpBacklash, NoTorqueReachesTheWheelInsideThePlay) {
  ReactionWheelPendulum plant{with_backlash()};
  // Gearbox output in the middle of the play, the motor driven: the wheel does not accelerate
  // until the play is taken up.
  plant.reset(std::array<double, 6>{0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  plant.set_actuators(std::array<double, 1>{1.0});
  plant.step(kDt);
  EXPECT_EQ(plant.state()[ReactionWheelPendulum::kWheelSpeed], 0.0);
  EXPECT_GT(plant.state()[ReactionWheelPendulum::kMotorSideSpeed], 0.0);
  int steps = 1;
  while (plant.state()[ReactionWheelPendulum::kWheelSpeed] == 0.0 && steps < 1000) {
    plant.step(kDt);
    ++steps;
  }
  const double side = plant.state()[ReactionWheelPendulum::kMotorSideAngle];
  const double wheel_rel = plant.state()[ReactionWheelPendulum::kWheelAngle] -
                           plant.state()[ReactionWheelPendulum::kTheta];
  EXPECT_GT(steps, 1);
  EXPECT_NEAR(side - wheel_rel, 0.01, 0.002);  // contact at half the dead band
}

TEST(RwpBacklash, MomentumAndEnergyConservedWithoutFriction) {
  RwpParams p = with_backlash();
  p.pivot_friction_Nms = 0.0;
  p.motor_friction_Nms = 0.0;
  p.gravity_m_s2 = 0.0;  // angular momentum is then conserved exactly
  p.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;
  ReactionWheelPendulum plant{p};
  // The gearbox output rattles in the play against a wheel moving the other way.
  plant.reset(std::array<double, 6>{0.1, 0.5, 0.0, -3.0, 0.0, 4.0});
  const double e0 = plant.total_energy_J();
  const double l0 = plant.angular_momentum_Nms();
  double max_e = 0.0, max_l = 0.0;
  for (int k = 0; k < 100000; ++k) {
    plant.step(kDt);
    max_e = std::max(max_e, std::abs(plant.total_energy_J() - e0) / std::abs(e0));
    max_l = std::max(max_l, std::abs(plant.angular_momentum_Nms() - l0) / std::abs(l0));
  }
  std::printf("rwp backlash: relative energy drift %.2e, momentum %.2e\n", max_e, max_l);
  EXPECT_LT(max_e, 1e-6);
  EXPECT_LT(max_l, 1e-12);
}

TEST(RwpBacklash, MotorEncoderFollowsTheGearboxOutputNotTheWheel) {
  ReactionWheelPendulum plant{with_backlash()};
  plant.reset(std::array<double, 6>{0.0, 0.0, 0.0, 0.0, 0.009, 0.0});
  std::array<int32_t, 2> c{};
  plant.read_sensors(c);
  EXPECT_EQ(c[1], plant.motor_encoder().counts(14.0 * 0.009));
}

}  // namespace
}  // namespace hil::plant
