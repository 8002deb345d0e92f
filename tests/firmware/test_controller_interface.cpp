// The portable fw::Controller interface over the three reference controllers: codes in port
// order give the same duty as the controllers' own calls, short frames are ignored, and the
// sensor sequence number acted on is reported.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "hil/fw/cart_pendulum_controller.hpp"
#include "hil/fw/controller.hpp"
#include "hil/fw/robot_balance_controller.hpp"
#include "hil/fw/rwp_lqr_controller.hpp"
#include "hil/fw/rwp_swing_up_controller.hpp"

namespace hil::fw {
namespace {

// One period's duty; every channel the controller drives gets it (the robot's two motors), and
// only actuator_count() entries are written.
double compute_one(Controller& c) {
  std::array<double, 4> duty{9, 9, 9, 9};
  const std::size_t n = c.actuator_count();
  EXPECT_EQ(c.compute(duty), n);
  for (std::size_t i = 1; i < n; ++i) EXPECT_EQ(duty[i], duty[0]) << i;
  EXPECT_EQ(duty[n], 9.0);
  return duty[0];
}

TEST(ControllerInterface, RwpPortsZeroAndOneAreThePendulumAndMotorCounts) {
  RwpLqrController direct{RwpControllerConfig{}}, via{RwpControllerConfig{}};
  Controller& c = via;
  EXPECT_EQ(c.actuator_count(), 1U);
  EXPECT_DOUBLE_EQ(c.control_period_s(), 0.005);
  const std::array<int32_t, 1> short_frame{100};
  c.on_sensor(1, short_frame);
  EXPECT_FALSE(c.has_sensor());
  for (uint32_t seq = 2; seq < 6; ++seq) {
    const std::array<int32_t, 2> codes{static_cast<int32_t>(40 + 7 * seq),
                                       static_cast<int32_t>(-300 * seq)};
    direct.on_sensor(seq, codes[0], codes[1]);
    c.on_sensor(seq, codes);
    EXPECT_DOUBLE_EQ(compute_one(c), direct.update());
    EXPECT_EQ(c.sensor_seq_used(), seq);
  }
}

TEST(ControllerInterface, CartPortsZeroAndOneAreThePositionAndAngleCodes) {
  CartPendulumController direct{CartPendulumControllerConfig{}},
      via{CartPendulumControllerConfig{}};
  Controller& c = via;
  c.on_sensor(3, std::array<int32_t, 1>{2048});
  EXPECT_FALSE(c.has_sensor());
  for (uint32_t seq = 4; seq < 8; ++seq) {
    const std::array<int32_t, 2> codes{static_cast<int32_t>(2000 + seq),
                                       static_cast<int32_t>(2100 - 5 * seq)};
    direct.on_sensor(codes[0], codes[1]);
    c.on_sensor(seq, codes);
    EXPECT_DOUBLE_EQ(compute_one(c), direct.update());
    EXPECT_EQ(c.sensor_seq_used(), seq);
  }
}

TEST(ControllerInterface, RobotReadsItsConfiguredPortsAndIgnoresTruncatedFrames) {
  RobotBalanceControllerConfig cfg;
  RobotBalanceController direct{cfg}, via{cfg};
  EXPECT_EQ(via.actuator_count(), 2U);  // left and right motor
  Controller& c = via;
  std::array<int32_t, 9> codes{11, 11, 900, 0, 16000, 0, -250, 0, 860};
  c.on_sensor(1, std::span<const int32_t>(codes.data(), 4));  // a 4-channel link
  EXPECT_FALSE(c.has_sensor());
  for (uint32_t seq = 2; seq < 6; ++seq) {
    codes[6] = static_cast<int32_t>(-250 + 40 * seq);
    direct.on_sensor(static_cast<int16_t>(codes[2]), static_cast<int16_t>(codes[4]),
                     static_cast<int16_t>(codes[6]), codes[8]);
    c.on_sensor(seq, codes);
    EXPECT_DOUBLE_EQ(compute_one(c), direct.update());
    EXPECT_EQ(c.sensor_seq_used(), seq);
  }
}

// tilt_rad() (hil-fw --trip-deg) is the estimate the controller balances: the rwp pendulum's
// encoder angle (8192 counts per turn, 0 upright), and NaN for the swing-up, which starts hanging.
TEST(ControllerInterface, TiltIsTheBalancedAngleEstimateAndTheSwingUpHasNone) {
  RwpLqrController rwp{RwpControllerConfig{}};
  Controller& c = rwp;
  c.on_sensor(1, std::array<int32_t, 2>{8192 / 8, 0});  // 45 deg
  (void)compute_one(c);
  EXPECT_NEAR(c.tilt_rad(), std::numbers::pi / 4, 1e-12);
  EXPECT_DOUBLE_EQ(c.tilt_rad(), rwp.estimate().theta_rad);
  RwpSwingUpController swing{RwpSwingUpConfig{}};
  EXPECT_TRUE(std::isnan(static_cast<Controller&>(swing).tilt_rad()));
}

// reset() through the interface (hil-fw calls it after a stall): no sensor codes until the next
// frame, and the first period after it runs without the history (no velocity across the stall),
// as a freshly built controller would.
TEST(ControllerInterface, ResetForgetsTheCodesAndTheEstimatorHistory) {
  RwpLqrController fresh{RwpControllerConfig{}}, used{RwpControllerConfig{}};
  Controller& c = used;
  const std::array<int32_t, 2> before{10, 0}, after{200, 5000};
  c.on_sensor(1, before);
  compute_one(c);
  c.reset();
  EXPECT_FALSE(c.has_sensor());
  c.on_sensor(2, after);
  fresh.on_sensor(2, after[0], after[1]);
  EXPECT_DOUBLE_EQ(compute_one(c), fresh.update());
  EXPECT_EQ(c.sensor_seq_used(), 2u);
}

}  // namespace
}  // namespace hil::fw
