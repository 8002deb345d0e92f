// Closed loop with the firmware controllers, offline.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <utility>

#include "hil/model/closed_loop_sim.hpp"
#include "hil/plant/registry.hpp"

namespace hil::model {
namespace {

const std::filesystem::path kPresets = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";

TEST(ClosedLoopSim, RwpLqrBalancesFrom5Degrees) {
  auto plant = plant::make_plant("rwp", kPresets / "rwp.toml");
  auto controller = plant::make_reference_controller(*plant);
  SimOptions o;
  o.duration_s = 3.0;
  std::ostringstream csv;
  const auto r = run_closed_loop(*plant, *controller, o, &csv);
  EXPECT_EQ(r.steps, 30000U);
  EXPECT_LT(std::abs(r.final_balance_angle_rad), 0.01);
  EXPECT_NE(csv.str().find("time_s,theta_rad,theta_dot_rad_s"), std::string::npos);
}

TEST(ClosedLoopSim, CartPendulumStateFeedbackBalancesFrom3Degrees) {
  auto plant = plant::make_plant("cart_pendulum", kPresets / "cart_pendulum.toml");
  auto controller = plant::make_reference_controller(*plant);
  SimOptions o;
  o.duration_s = 5.0;
  const auto r = run_closed_loop(*plant, *controller, o, nullptr);
  EXPECT_LT(std::abs(r.final_balance_angle_rad), 0.01);
  EXPECT_LT(r.max_abs_balance_angle_rad, 0.5236);  // never reached the stop
}

TEST(ClosedLoopSim, RobotPaperPidFallsWithTheFirstMotor) {
  // The paper's practical result: with the first motor the robot falls in under 2 s. (Its claim
  // that the second motor fixes it is not reproduced in closed loop with the discrete PID; the
  // figures are printed and discussed in docs/models.md.)
  SimOptions o;
  o.duration_s = 2.0;
  const auto run_preset = [&](const char* preset) {
    auto plant = plant::make_plant("two_wheeled_robot", kPresets / preset);
    auto controller = plant::make_reference_controller(*plant);
    return run_closed_loop(*plant, *controller, o, nullptr);
  };
  const auto weak = run_preset("two_wheeled_robot.toml");
  const auto paper2 = run_preset("two_wheeled_robot_paper_motor2.toml");
  const auto physical2 = run_preset("two_wheeled_robot_motor2.toml");
  std::printf(
      "robot PID, max |psi| over 2 s from 2 deg: motor 1 %.3f rad, paper model motor 2 "
      "%.3f rad, physical model motor 2 %.3f rad\n",
      weak.max_abs_balance_angle_rad, paper2.max_abs_balance_angle_rad,
      physical2.max_abs_balance_angle_rad);
  EXPECT_GT(weak.max_abs_balance_angle_rad, 1.0);  // fell
  EXPECT_TRUE(std::isfinite(paper2.max_abs_balance_angle_rad));
  EXPECT_TRUE(std::isfinite(physical2.max_abs_balance_angle_rad));
}

// The reference controller with its output applied one control period late (out[n] is written
// at the next sample instant), as a slow DUT would.
class OnePeriodLate final : public fw::Controller {
 public:
  explicit OnePeriodLate(std::unique_ptr<fw::Controller> inner) : inner_(std::move(inner)) {}
  std::string_view name() const noexcept override { return "one period late"; }
  double control_period_s() const noexcept override { return inner_->control_period_s(); }
  std::size_t actuator_count() const noexcept override { return 1; }
  void on_sensor(std::uint32_t seq, std::span<const std::int32_t> s) noexcept override {
    inner_->on_sensor(seq, s);
  }
  bool has_sensor() const noexcept override { return inner_->has_sensor(); }
  std::uint32_t sensor_seq_used() const noexcept override { return inner_->sensor_seq_used(); }
  std::size_t compute(std::span<double> duty) noexcept override {
    if (duty.empty()) return 0;
    const double out = pending_;
    double next = 0.0;
    inner_->compute(std::span<double>(&next, 1));
    pending_ = next;
    duty[0] = out;
    return 1;
  }
  void reset() noexcept override {
    inner_->reset();
    pending_ = 0.0;
  }

 private:
  std::unique_ptr<fw::Controller> inner_;
  double pending_ = 0.0;
};

TEST(ClosedLoopSim, RobotMotor2FallsAlsoWhenThePidOutputIsLate) {
  // The linear analysis (robot_discrete_pid_test.cpp) finds the sampled motor-2 loop stable when
  // the PID output is applied one period late (largest |z| 0.961). The emulated loop does not
  // follow it: with the filter, the IMU registers, the 6 V clamp (2 deg asks for 7.7 V at once)
  // and the battery ADC the robot falls from 2 deg either way, with both motors. Pinned so that a
  // change of this behaviour is seen; docs/models.md.
  SimOptions o;
  o.duration_s = 5.0;
  const auto run_preset = [&](const char* preset, bool late) {
    auto plant = plant::make_plant("two_wheeled_robot", kPresets / preset);
    auto controller = plant::make_reference_controller(*plant);
    if (late) controller = std::make_unique<OnePeriodLate>(std::move(controller));
    return run_closed_loop(*plant, *controller, o, nullptr);
  };
  for (const char* preset : {"two_wheeled_robot_motor2.toml", "two_wheeled_robot_paper_motor2.toml",
                             "two_wheeled_robot.toml"}) {
    const auto at_once = run_preset(preset, false);
    const auto late = run_preset(preset, true);
    std::printf("%s, 5 s from 2 deg: max |psi| %.4f rad at once, %.4f rad one period late\n",
                preset, at_once.max_abs_balance_angle_rad, late.max_abs_balance_angle_rad);
    EXPECT_GT(at_once.max_abs_balance_angle_rad, 1.0) << preset;
    EXPECT_GT(late.max_abs_balance_angle_rad, 1.0) << preset;
  }
}

}  // namespace
}  // namespace hil::model
