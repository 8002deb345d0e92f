// wrap_angle_rad: the one definition of "angle from upright, modulo a turn" (rig verdict, monitor
// summary, tests).
#include <gtest/gtest.h>

#include <numbers>

#include "hil/rt/angle.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

TEST(WrapAngle, TurnsAreTakenAwayIntoMinusPiToPi) {
  EXPECT_DOUBLE_EQ(hil::rt::wrap_angle_rad(0.1), 0.1);
  EXPECT_DOUBLE_EQ(hil::rt::wrap_angle_rad(-0.1), -0.1);
  EXPECT_NEAR(hil::rt::wrap_angle_rad(2 * kPi + 0.1), 0.1, 1e-15);
  EXPECT_NEAR(hil::rt::wrap_angle_rad(-6 * kPi - 0.1), -0.1, 1e-14);
  EXPECT_NEAR(hil::rt::wrap_angle_rad(kPi + 0.1), -kPi + 0.1, 1e-15);  // just past hanging down
  EXPECT_DOUBLE_EQ(hil::rt::wrap_angle_rad(kPi), -kPi);                // the half-open end
  EXPECT_DOUBLE_EQ(hil::rt::wrap_angle_rad(-kPi), -kPi);
}

}  // namespace
