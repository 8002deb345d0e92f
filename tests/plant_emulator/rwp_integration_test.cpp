// The fixed-step RK4 of ReactionWheelPendulum::step against (a) itself at a 10x smaller step and
// (b) an adaptive Dormand-Prince 5(4) integrator written here, on a different formulation of the
// same physics (angular momentum about the pivot and wheel motion relative to the body as state).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <initializer_list>
#include <numbers>
#include <span>
#include <utility>

#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "rwp_test_support.hpp"

namespace hil::plant {
namespace {

using Vec4 = std::array<double, 4>;

// Piecewise-constant duty on a 1 ms grid, with saturation (|1.5 sin| > 1) and zero-duty stretches.
double profile_duty(std::size_t ms) {
  if ((ms / 100) % 4 == 3) return 0.0;
  const double t = static_cast<double>(ms) * 1e-3;
  return 1.5 * std::sin(2.0 * std::numbers::pi * 1.3 * t);
}

// Momentum formulation: y = [theta, L = J_p th_d + J_w w_w, psi = phi_w - theta, w_r = w_w - th_d].
// Written from the equations in docs/models.md, not from the plant's code.
struct MomentumModel {
  RwpParams p;
  double voltage_V = 0.0;
  bool open = false;

  Vec4 rate(const Vec4& y) const {
    const double theta = y[0], momentum = y[1], rel_speed = y[3];
    const double jp = p.pendulum_inertia_kgm2, jw = p.wheel_inertia_kgm2;
    const double theta_dot = (momentum - jw * rel_speed) / (jp + jw);
    const double wheel_speed = rel_speed + theta_dot;
    const double motor_speed = p.motor_speed_relative ? rel_speed : wheel_speed;
    const double emf_V = p.gear_ratio * p.back_emf_V_s * motor_speed;
    const double current = open ? 0.0 : (voltage_V - emf_V) / p.armature_resistance_ohm;
    const double tau =
        p.gear_ratio * p.torque_constant_Nm_A * current - p.motor_friction_Nms * motor_speed;
    const double external =
        p.total_mass_kg() * p.gravity_m_s2 * p.com_distance_m * std::sin(theta) -
        p.pivot_friction_Nms * theta_dot;
    // w_r' = w_w' - th_dd = tau / J_w - (external - tau) / J_p
    return {theta_dot, external, rel_speed, tau / jw - (external - tau) / jp};
  }

  Vec4 from_state(const Vec4& x) const {
    return {x[0], p.pendulum_inertia_kgm2 * x[1] + p.wheel_inertia_kgm2 * x[3], x[2] - x[0],
            x[3] - x[1]};
  }
  Vec4 to_state(const Vec4& y) const {
    const double jp = p.pendulum_inertia_kgm2, jw = p.wheel_inertia_kgm2;
    const double theta_dot = (y[1] - jw * y[3]) / (jp + jw);
    return {y[0], theta_dot, y[2] + y[0], y[3] + theta_dot};
  }
};

Vec4 axpy(const Vec4& y, double h, std::initializer_list<std::pair<double, const Vec4*>> terms) {
  Vec4 out = y;
  for (const auto& [a, k] : terms) {
    for (std::size_t i = 0; i < 4; ++i) out[i] += h * a * (*k)[i];
  }
  return out;
}

// Adaptive Dormand-Prince 5(4) with local extrapolation, integrating exactly to t_end.
void dormand_prince(const MomentumModel& model, Vec4& y, double duration_s, double& h, int& steps) {
  constexpr double kTol = 1e-12;
  double t = 0.0;
  while (t < duration_s) {
    h = std::min(h, duration_s - t);
    const Vec4 k1 = model.rate(y);
    const Vec4 k2 = model.rate(axpy(y, h, {{1.0 / 5, &k1}}));
    const Vec4 k3 = model.rate(axpy(y, h, {{3.0 / 40, &k1}, {9.0 / 40, &k2}}));
    const Vec4 k4 = model.rate(axpy(y, h, {{44.0 / 45, &k1}, {-56.0 / 15, &k2}, {32.0 / 9, &k3}}));
    const Vec4 k5 = model.rate(axpy(y, h,
                                    {{19372.0 / 6561, &k1},
                                     {-25360.0 / 2187, &k2},
                                     {64448.0 / 6561, &k3},
                                     {-212.0 / 729, &k4}}));
    const Vec4 k6 = model.rate(axpy(y, h,
                                    {{9017.0 / 3168, &k1},
                                     {-355.0 / 33, &k2},
                                     {46732.0 / 5247, &k3},
                                     {49.0 / 176, &k4},
                                     {-5103.0 / 18656, &k5}}));
    const Vec4 y5 = axpy(y, h,
                         {{35.0 / 384, &k1},
                          {500.0 / 1113, &k3},
                          {125.0 / 192, &k4},
                          {-2187.0 / 6784, &k5},
                          {11.0 / 84, &k6}});
    const Vec4 k7 = model.rate(y5);
    // Error = y5 - y4 with the embedded 4th-order weights.
    const Vec4 err = axpy(Vec4{}, h,
                          {{35.0 / 384 - 5179.0 / 57600, &k1},
                           {500.0 / 1113 - 7571.0 / 16695, &k3},
                           {125.0 / 192 - 393.0 / 640, &k4},
                           {-2187.0 / 6784 + 92097.0 / 339200, &k5},
                           {11.0 / 84 - 187.0 / 2100, &k6},
                           {-1.0 / 40, &k7}});
    double norm = 0.0;
    for (std::size_t i = 0; i < 4; ++i) {
      const double scale = kTol + kTol * std::max(std::abs(y[i]), std::abs(y5[i]));
      norm = std::max(norm, std::abs(err[i]) / scale);
    }
    if (norm <= 1.0) {
      t += h;
      y = y5;
      ++steps;
    }
    const double factor = norm == 0.0 ? 5.0 : 0.9 * std::pow(norm, -0.2);
    h *= std::clamp(factor, 0.2, 5.0);
  }
}

double scaled_difference(const Vec4& a, std::span<const double> b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(a[i])));
  }
  return worst;
}

struct IntegrationCase {
  const char* name;
  bool relative;
  HBridgeParams::ZeroDutyMode zero_mode;
};

class RwpIntegration : public ::testing::TestWithParam<IntegrationCase> {};

TEST_P(RwpIntegration, Rk4AgreesWithFinerStepAndAdaptiveReference) {
  RwpParams params;
  params.motor_speed_relative = GetParam().relative;
  params.hbridge.zero_mode = GetParam().zero_mode;
  const Vec4 x0{0.0872665, 0.0, 0.0, 0.0};
  auto coarse = test::make_rwp(params, x0);  // 10 kHz
  auto fine = test::make_rwp(params, x0);    // 100 kHz
  MomentumModel reference{params};
  Vec4 y = reference.from_state(x0);
  double h = 1e-5;
  int dp_steps = 0;

  double worst_fine = 0.0, worst_reference = 0.0, max_theta = 0.0;
  constexpr std::size_t kMilliseconds = 3000;
  for (std::size_t ms = 0; ms < kMilliseconds; ++ms) {
    const double duty = profile_duty(ms);
    const std::array<double, 1> u{duty};
    coarse.set_actuators(u);
    fine.set_actuators(u);
    for (int k = 0; k < 10; ++k) coarse.step(1e-4);
    for (int k = 0; k < 100; ++k) fine.step(1e-5);
    // The reference sees the same bridge behaviour, derived independently here.
    reference.voltage_V = params.hbridge.supply_V * std::clamp(duty, -1.0, 1.0);
    reference.open = params.hbridge.zero_mode == HBridgeParams::ZeroDutyMode::kCoast && duty == 0.0;
    dormand_prince(reference, y, 1e-3, h, dp_steps);

    const auto xc = coarse.state();
    Vec4 xf{};
    std::copy(fine.state().begin(), fine.state().end(), xf.begin());
    worst_fine = std::max(worst_fine, scaled_difference(xf, xc));
    worst_reference = std::max(worst_reference, scaled_difference(reference.to_state(y), xc));
    max_theta = std::max(max_theta, std::abs(xc[0]));
  }
  EXPECT_LT(worst_fine, 1e-6);
  EXPECT_LT(worst_reference, 1e-6);
  EXPECT_GT(max_theta, 1.0) << "the run must leave the linear region";
  EXPECT_GT(dp_steps, 3000);
  std::printf("%s: 3 s, max scaled state difference vs 100 kHz RK4 %.3g, vs DP45 %.3g (%d steps)\n",
              GetParam().name, worst_fine, worst_reference, dp_steps);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, RwpIntegration,
    ::testing::Values(IntegrationCase{"RelativeBrake", true, HBridgeParams::ZeroDutyMode::kBrake},
                      IntegrationCase{"RelativeCoast", true, HBridgeParams::ZeroDutyMode::kCoast},
                      IntegrationCase{"AbsoluteBrake", false, HBridgeParams::ZeroDutyMode::kBrake}),
    [](const ::testing::TestParamInfo<IntegrationCase>& param_info) {
      return param_info.param.name;
    });

}  // namespace
}  // namespace hil::plant
