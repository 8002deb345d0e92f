// Properties every plant must have: convergence of the fixed-step integration, no heap allocation
// on the loop thread, a factory that builds each from its preset, encoders on the quantum.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/gaussian_noise.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/registry.hpp"
#include "hil/plant/two_wheeled_robot.hpp"

namespace hil::plant {
namespace {

const std::filesystem::path kPresets = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";

struct PlantCase {
  std::string plant;
  std::string preset;
  // Random initial state: centre +- spread per state.
  std::vector<double> spread;
  double duty;  // a constant input during the run
};

std::vector<PlantCase> cases() {
  return {
      {"rwp", "rwp.toml", {0.3, 1.0, 1.0, 5.0}, 0.3},
      {"rwp", "rwp_paper_simplified.toml", {0.3, 1.0, 1.0, 5.0}, -0.3},
      {"rwp", "rwp_backlash.toml", {0.3, 1.0, 1.0, 5.0}, 0.3},
      {"cart_pendulum", "cart_pendulum.toml", {0.1, 0.2, 0.3, 0.5}, 0.2},
      {"cart_pendulum", "cart_pendulum_dc_motor.toml", {0.1, 0.2, 0.3, 0.5}, 0.1},
      {"two_wheeled_robot", "two_wheeled_robot.toml", {1.0, 0.3, 2.0, 1.0}, 0.2},
      {"two_wheeled_robot", "two_wheeled_robot_motor2.toml", {1.0, 0.3, 2.0, 1.0}, 0.2},
      {"two_wheeled_robot", "two_wheeled_robot_motor2_noisy_imu.toml", {1.0, 0.3, 2.0, 1.0}, 0.2},
  };
}

std::string case_name(const PlantCase& c) {
  return c.preset;
}

class EveryPlant : public ::testing::TestWithParam<PlantCase> {};

std::vector<std::vector<double>> trajectory(Plant& plant, const std::vector<double>& x0,
                                            double duty, double dt, int substeps, int samples,
                                            int steps_per_sample) {
  plant.reset(x0);
  plant.set_actuators(std::span<const double>(&duty, 1));
  std::vector<std::vector<double>> out;
  for (int s = 0; s < samples; ++s) {
    for (int k = 0; k < steps_per_sample * substeps; ++k) plant.step(dt / substeps);
    out.emplace_back(plant.state().begin(), plant.state().end());
  }
  return out;
}

// 2 s at the preset's step against 10x smaller steps, from 5 seeded random states: every state
// agrees to 1e-6 of its own range over the run (relative, per state).
TEST_P(EveryPlant, TwoSecondsAtTheDefaultStepConvergeTo1e6) {
  const auto& c = GetParam();
  auto plant = make_plant(c.plant, kPresets / c.preset);
  const double dt = plant->nominal_step_s();
  ASSERT_GT(dt, 0.0);
  GaussianNoise rng{2024};
  double worst = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> x0(plant->state().size(), 0.0);
    for (std::size_t i = 0; i < c.spread.size(); ++i)
      x0[i] = c.spread[i] * (2.0 * rng.uniform() - 1.0);
    const int samples = 200, per_sample = static_cast<int>(std::lround(0.01 / dt));
    const auto coarse = trajectory(*plant, x0, c.duty, dt, 1, samples, per_sample);
    const auto fine = trajectory(*plant, x0, c.duty, dt, 10, samples, per_sample);
    ASSERT_NEAR(plant->time_s(), 2.0, 1e-9);
    for (std::size_t i = 0; i < x0.size(); ++i) {
      double range = 0.0, diff = 0.0;
      for (int s = 0; s < samples; ++s) {
        range = std::max(range, std::abs(fine[static_cast<std::size_t>(s)][i]));
        diff = std::max(diff, std::abs(coarse[static_cast<std::size_t>(s)][i] -
                                       fine[static_cast<std::size_t>(s)][i]));
      }
      const double relative = diff / std::max(range, 1e-9);
      worst = std::max(worst, relative);
      EXPECT_LT(relative, 1e-6) << c.preset << " trial " << trial << " state "
                                << plant->state_names()[i] << " range " << range;
    }
  }
  std::printf("%s: worst relative difference vs 10x smaller step %.2e\n", c.preset.c_str(), worst);
}

TEST_P(EveryPlant, LoopCallsDoNotAllocate) {
  const auto& c = GetParam();
  auto plant = make_plant(c.plant, kPresets / c.preset);
  std::vector<double> x0(plant->state().size(), 0.0);
  for (std::size_t i = 0; i < c.spread.size(); ++i) x0[i] = 0.5 * c.spread[i];
  plant->reset(x0);
  std::array<int32_t, 16> sensors{};
  const std::span<int32_t> s(sensors.data(), plant->sensor_count());
  double sink = 0.0;
  const std::size_t before = test::allocation_count();
  for (int k = 0; k < 20000; ++k) {
    const std::array<double, 1> duty{(k % 2000) < 1000 ? 0.8 : -0.8};
    plant->set_actuators(duty);
    plant->step(plant->nominal_step_s());
    plant->read_sensors(s);
    sink += plant->state()[0] + find_plant(c.plant).judged.value(*plant) + plant->time_s() +
            plant->energy_J();
  }
  const std::size_t after = test::allocation_count();
  EXPECT_EQ(after - before, 0U) << c.preset;
  EXPECT_TRUE(std::isfinite(sink));
}

TEST_P(EveryPlant, ExposesItsDynamicsAndNames) {
  const auto& c = GetParam();
  auto plant = make_plant(c.plant, kPresets / c.preset);
  EXPECT_EQ(plant->name(), c.plant);
  EXPECT_EQ(plant->state_names().size(), plant->state().size());
  EXPECT_EQ(plant->sensor_ports().size(), plant->sensor_count());
  EXPECT_EQ(plant->actuator_ports().size(), plant->actuator_count());
  EXPECT_EQ(plant->input_count(), plant->actuator_count());
  std::vector<double> dx(plant->state().size());
  const std::vector<double> u(plant->input_count(), 0.0);
  EXPECT_TRUE(plant->evaluate_derivative(plant->state(), u, dx));
  EXPECT_TRUE(std::isfinite(plant->energy_J()));
  std::vector<double> wrong(plant->state().size() + 1);
  EXPECT_FALSE(plant->evaluate_derivative(wrong, u, dx));
}

INSTANTIATE_TEST_SUITE_P(Presets, EveryPlant, ::testing::ValuesIn(cases()),
                         [](const auto& test_info) {
                           std::string n = case_name(test_info.param);
                           for (auto& ch : n) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return n;
                         });

TEST(EveryPlantFactory, KnowsAllThreePlants) {
  ASSERT_EQ(plant_names().size(), 3U);
  EXPECT_EQ(plant_names()[0], "rwp");
  EXPECT_EQ(plant_names()[1], "cart_pendulum");
  EXPECT_EQ(plant_names()[2], "two_wheeled_robot");
}

TEST(EveryPlantEncoders, CountsAreExactMultiplesOfTheAngleQuantum) {
  // The counts a plant reports decode to c * quantum and lie within one quantum below the true
  // angle, for the RWP's two encoders and the robot's wheel encoders.
  ReactionWheelPendulum rwp{RwpParams{}};
  TwoWheeledRobot robot{TwoWheeledRobotParams{}};
  GaussianNoise rng{5};
  for (int i = 0; i < 2000; ++i) {
    const std::array<double, 4> x{2 * rng.uniform() - 1, 0, 50 * rng.uniform(), 0};
    rwp.reset(x);
    std::array<int32_t, 2> c{};
    rwp.read_sensors(c);
    const double q_p = rwp.pendulum_encoder().quantum_rad();
    const double q_m = rwp.motor_encoder().quantum_rad();
    const double motor_angle = rwp.params().gear_ratio * (x[2] - x[0]);
    ASSERT_EQ(rwp.pendulum_encoder().angle_rad(c[0]), c[0] * q_p);
    ASSERT_LE(c[0] * q_p, x[0]);
    ASSERT_GT((c[0] + 1) * q_p, x[0]);
    ASSERT_LE(c[1] * q_m, motor_angle);
    ASSERT_GT((c[1] + 1) * q_m, motor_angle);
    const std::array<double, 4> y{20 * rng.uniform() - 10, 0.5 * rng.uniform(), 0, 0};
    robot.reset(y);
    std::array<int32_t, TwoWheeledRobot::kSensorCount> s{};
    robot.read_sensors(s);
    const double q_w = robot.wheel_encoder().quantum_rad();
    ASSERT_LE(s[0] * q_w, y[0] + y[1]);
    ASSERT_GT((s[0] + 1) * q_w, y[0] + y[1]);
  }
}

}  // namespace
}  // namespace hil::plant
