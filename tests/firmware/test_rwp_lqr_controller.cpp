#include <gtest/gtest.h>

#include <array>

#include <cmath>

#include "hil/fw/rwp_lqr_controller.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"

namespace {

using hil::fw::RwpControllerConfig;
using hil::fw::RwpLqrController;
constexpr double kPi = 3.14159265358979323846;

TEST(RwpLqrController, OutputsNothingBeforeTheFirstSensorFrame) {
  RwpLqrController c(RwpControllerConfig{});
  EXPECT_FALSE(c.has_sensor());
  EXPECT_EQ(c.update(), 0.0);
}

TEST(RwpLqrController, AngleFromCountsAndTheGainSign) {
  RwpControllerConfig cfg;
  cfg.max_duty = 100.0;  // no saturation for this check
  RwpLqrController c(cfg);
  const int32_t counts = 8192 / 360;  // ~1 degree
  c.on_sensor(7, counts, 0);
  std::array<double, 1> duty{};
  ASSERT_EQ(c.compute(duty), 1u);
  const double u = duty[0];
  const double theta = counts * 2 * kPi / 8192;
  EXPECT_NEAR(c.estimate().theta_rad, theta, 1e-12);
  // First update: no speed estimate yet, so u = -K0 * theta (positive for theta > 0).
  EXPECT_NEAR(u, 55.4067 * theta, 1e-9);
  EXPECT_EQ(c.sensor_seq_used(), 7u);
}

TEST(RwpLqrController, SaturatesAtMaxDuty) {
  RwpLqrController c(RwpControllerConfig{});
  c.on_sensor(0, 8192 / 8, 0);  // 45 degrees
  EXPECT_EQ(c.update(), 1.0);
  c.on_sensor(1, -8192 / 8, 0);
  EXPECT_EQ(c.update(), -1.0);
}

TEST(RwpLqrController, SpeedEstimatesSurviveCounterWrapAround) {
  RwpControllerConfig cfg;
  cfg.velocity_filter_hz = 1e6;  // filter off: raw differences
  RwpLqrController c(cfg);
  const int32_t near_max = INT32_MAX - 10;
  c.on_sensor(0, 0, near_max);
  c.update();
  c.on_sensor(1, 0, static_cast<int32_t>(static_cast<uint32_t>(near_max) + 100u));  // wrapped
  c.update();
  const double expected = 100 * 2 * kPi / (2048 * 14.0) / 0.005;
  EXPECT_NEAR(c.estimate().wheel_speed_rad_s, expected, 1e-9);
  EXPECT_EQ(hil::fw::count_delta(INT32_MIN, INT32_MAX), 1);
}

TEST(RwpLqrController, AngleIsWrappedIntoPlusMinusPi) {
  RwpLqrController c(RwpControllerConfig{});
  c.on_sensor(0, 8192 + 100, 0);  // one full turn plus 100 counts
  c.update();
  EXPECT_NEAR(c.estimate().theta_rad, 100 * 2 * kPi / 8192, 1e-12);
  c.on_sensor(1, -8192 * 3 - 100, 0);
  c.update();
  EXPECT_NEAR(c.estimate().theta_rad, -100 * 2 * kPi / 8192, 1e-12);
}

// The portable core against the physical plant model in one process (no link, no timing):
// from 5 degrees it balances, using only what the encoders report, sampled at 200 Hz.
TEST(RwpLqrController, BalancesThePhysicalPlantFromFiveDegrees) {
  hil::plant::RwpParams params;
  params.initial_state = {5.0 * kPi / 180.0, 0, 0, 0};
  hil::plant::ReactionWheelPendulum plant(params);
  RwpLqrController c(RwpControllerConfig{});
  const int steps_per_control = static_cast<int>(params.rate_hz / 200.0);
  double duty = 0, last_above = -1, max_late = 0;
  std::array<int32_t, 2> counts{};
  for (int k = 0; k < 10 * 200; ++k) {
    plant.read_sensors(counts);
    c.on_sensor(static_cast<uint32_t>(k), counts[0], counts[1]);
    duty = c.update();
    plant.set_actuators(std::span<const double>(&duty, 1));
    for (int i = 0; i < steps_per_control; ++i) {
      plant.step(1.0 / params.rate_hz);
      const double a = std::abs(plant.theta_wrapped_rad()) * 180.0 / kPi;
      if (a > 0.5) last_above = plant.time_s();
      if (plant.time_s() > 5.0) max_late = std::max(max_late, a);
    }
  }
  EXPECT_LT(last_above, 2.0);
  EXPECT_GT(last_above, 0.0);
  EXPECT_LT(max_late, 0.5);
}

}  // namespace
