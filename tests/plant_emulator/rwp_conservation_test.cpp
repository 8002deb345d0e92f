// Conservation laws the model must obey: energy without dissipation, angular momentum about the
// pivot up to the gravity impulse, the work-energy theorem, and dissipation with friction.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "rwp_test_support.hpp"

namespace hil::plant {
namespace {

using test::frictionless_params;
using test::make_rwp;

constexpr double kDt = 1e-4;  // 10 kHz

TEST(RwpEnergy, ConservedWhenCoastingWithoutFriction) {
  RwpParams params = frictionless_params();
  params.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;
  // Starts near upright with the wheel spinning; falls through the bottom and swings over the top.
  auto plant = make_rwp(params, {0.3, 2.0, 0.0, 20.0});
  plant.set_actuators(std::array<double, 1>{0.0});
  ASSERT_TRUE(plant.h_bridge().open_circuit());

  const double e0 = plant.total_energy_J();
  double max_rel_error = 0.0, min_cos = 1.0;
  for (int k = 0; k < 100000; ++k) {
    plant.step(kDt);
    max_rel_error = std::max(max_rel_error, std::abs(plant.total_energy_J() - e0) / std::abs(e0));
    min_cos = std::min(min_cos, std::cos(plant.state()[0]));
  }
  EXPECT_LT(max_rel_error, 1e-9);  // the brief asks for 1e-6; RK4 at 10 kHz does ~1e-13
  std::printf("energy, coasting frictionless, 10 s at 10 kHz: max relative drift %.3g\n",
              max_rel_error);
  EXPECT_LT(min_cos, -0.99) << "the test state must swing through large angles (past hanging)";
  EXPECT_NEAR(plant.time_s(), 10.0, 1e-9);
}

// L = J_p th_d + J_w w_w about the pivot changes only by the gravity impulse: the motor torque is
// internal (+tau on the wheel, -tau on the body). Checked along the whole run with the trapezoid
// rule plus its end correction (Euler-Maclaurin), which is O(dt^4) accurate here because
// d/dt (M g d sin th) = M g d cos th * th_d is known exactly.
struct MomentumCase {
  const char* name;
  bool relative;
  bool driving;
};

class RwpAngularMomentum : public ::testing::TestWithParam<MomentumCase> {};

TEST_P(RwpAngularMomentum, ChangesOnlyByGravityImpulse) {
  RwpParams params = frictionless_params();
  params.motor_speed_relative = GetParam().relative;
  auto plant = make_rwp(params, {0.2, -1.0, 0.0, 3.0});
  const double mgd = params.total_mass_kg() * params.gravity_m_s2 * params.com_distance_m;
  const auto torque_rate = [&] { return mgd * std::cos(plant.state()[0]) * plant.state()[1]; };

  const double l0 = plant.angular_momentum_Nms();
  const double tau0 = plant.gravity_torque_Nm();
  const double rate0 = torque_rate();
  double sum = 0.0;  // sum of interior + final samples
  double max_error = 0.0, max_impulse = 0.0, max_abs_wheel = 0.0;
  for (std::size_t k = 0; k < 50000; ++k) {
    const double duty = GetParam().driving ? test::square_wave_duty(k, 10) : 0.0;
    plant.set_actuators(std::array<double, 1>{duty});
    plant.step(kDt);
    const double tau = plant.gravity_torque_Nm();
    sum += tau;
    const double trapezoid = kDt * (sum + 0.5 * (tau0 - tau));
    const double impulse = trapezoid - kDt * kDt / 12.0 * (torque_rate() - rate0);
    max_error = std::max(max_error, std::abs(plant.angular_momentum_Nms() - l0 - impulse));
    max_impulse = std::max(max_impulse, std::abs(impulse));
    max_abs_wheel = std::max(max_abs_wheel, std::abs(plant.state()[3]));
  }
  EXPECT_GT(max_impulse, 0.1);
  std::printf("angular momentum (%s): max |dL - gravity impulse| = %.3g N m s of max %.3g\n",
              GetParam().name, max_error, max_impulse);
  EXPECT_LT(max_error, 1e-9 * max_impulse);
  if (GetParam().driving) {
    EXPECT_GT(max_abs_wheel, 5.0) << "the motor must actually exchange momentum with the wheel";
  }
}

INSTANTIATE_TEST_SUITE_P(Variants, RwpAngularMomentum,
                         ::testing::Values(MomentumCase{"RelativeUnpowered", true, false},
                                           MomentumCase{"RelativeDriving", true, true},
                                           MomentumCase{"AbsoluteDriving", false, true}),
                         [](const ::testing::TestParamInfo<MomentumCase>& param_info) {
                           return param_info.param.name;
                         });

// dE/dt = -B_p th_d^2 + tau (w_w - th_d): the motor does work tau on the wheel-vs-body rotation.
// Integrated with Simpson's rule over pairs of steps at the pairs' held duty (the trapezoid rule
// is not accurate enough: the wheel's fast electrical mode makes the power curve sharply bent).
TEST(RwpEnergy, WorkEnergyTheoremWithMotorAndFriction) {
  for (const bool relative : {true, false}) {
    RwpParams params;  // all frictions on
    params.motor_speed_relative = relative;
    auto plant = make_rwp(params, {0.1, 0.0, 0.0, 0.0});
    const auto power_W = [&] {
      const auto x = plant.state();
      return -params.pivot_friction_Nms * x[1] * x[1] + plant.motor_torque_Nm() * (x[3] - x[1]);
    };
    const double e0 = plant.total_energy_J();
    double work = 0.0, max_error = 0.0, max_abs_work = 0.0;
    for (std::size_t k = 0; k < 30000;
         k += 2) {  // duty changes every 10 steps: pairs never straddle
      plant.set_actuators(std::array<double, 1>{test::square_wave_duty(k, 10)});
      const double p0 = power_W();
      plant.step(kDt);
      const double p1 = power_W();
      plant.step(kDt);
      work += kDt / 3.0 * (p0 + 4.0 * p1 + power_W());
      max_error = std::max(max_error, std::abs(plant.total_energy_J() - e0 - work));
      max_abs_work = std::max(max_abs_work, std::abs(work));
    }
    EXPECT_GT(max_abs_work, 0.05) << "relative=" << relative;
    EXPECT_LT(max_error, 1e-7 * max_abs_work) << "relative=" << relative;
    std::printf("work-energy (relative=%d): max |dE - W| = %.3g J of max |W| = %.3g J\n",
                relative ? 1 : 0, max_error, max_abs_work);
  }
}

TEST(RwpDissipation, EnergyNeverIncreasesWhenBraking) {
  const RwpParams params;  // frictions on, brake mode, physical (relative) model
  ASSERT_TRUE(params.motor_speed_relative);
  ASSERT_EQ(params.hbridge.zero_mode, HBridgeParams::ZeroDutyMode::kBrake);
  auto plant = make_rwp(params, {0.3, 3.0, 0.0, 30.0});
  plant.set_actuators(std::array<double, 1>{0.0});
  double previous = plant.total_energy_J();
  const double e0 = previous;
  double max_increase = 0.0;
  for (int k = 0; k < 100000; ++k) {
    plant.step(kDt);
    const double e = plant.total_energy_J();
    max_increase = std::max(max_increase, e - previous);
    previous = e;
  }
  EXPECT_LE(max_increase, 1e-13);
  std::printf("dissipation: largest one-step energy increase %.3g J; E %.4f -> %.4f J\n",
              max_increase, e0, previous);
  EXPECT_LT(previous, e0 - 0.5) << "friction and the braking current must remove energy";
}

// Why the physical model uses the relative speed: with the paper's absolute-speed simplification
// the "friction" torque -B w_w is not dissipative; while the wheel lags the swinging body it pumps
// energy in (dE/dt = -c w_w (w_w - th_d) > 0 for 0 < w_w < th_d).
TEST(RwpDissipation, PaperSimplificationCanInjectEnergyWhenBraking) {
  RwpParams params;
  params.motor_speed_relative = false;
  auto plant = make_rwp(params, {std::numbers::pi, 5.0, 0.0, 2.5});
  plant.set_actuators(std::array<double, 1>{0.0});
  const double e0 = plant.total_energy_J();
  plant.step(kDt);
  EXPECT_GT(plant.total_energy_J(), e0);

  params.motor_speed_relative = true;
  auto physical = make_rwp(params, {std::numbers::pi, 5.0, 0.0, 2.5});
  physical.set_actuators(std::array<double, 1>{0.0});
  physical.step(kDt);
  EXPECT_LT(physical.total_energy_J(), e0);
}

}  // namespace
}  // namespace hil::plant
