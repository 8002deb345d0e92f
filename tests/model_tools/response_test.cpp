// Impulse and step responses (hil/model/response.hpp) against closed forms, a hand-written
// difference equation, and seed 002's published closed-loop impulse peaks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "hil/fw/tustin_pid.hpp"
#include "hil/model/response.hpp"
#include "hil/model/transfer_function.hpp"
#include "hil/plant/two_wheeled_robot.hpp"
#include "hil/plant/two_wheeled_robot_config.hpp"

namespace hil::model {
namespace {

const std::filesystem::path kPresets = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";

StateSpace robot_paper_psi(const char* preset) {
  const auto m = plant::two_wheeled_robot_paper_linear_model(
      plant::load_two_wheeled_robot_params(kPresets / preset));
  StateSpace s{m.A, m.B, Eigen::MatrixXd::Zero(1, 4), Eigen::MatrixXd::Zero(1, 1), 0.0};
  s.C(0, plant::TwoWheeledRobot::kPsi) = 1.0;
  return s;
}

// The paper's printed eq. 66: psi/U = 339.2 s / (s^3 + 220.8 s^2 - 390.8 s - 19250).
StateSpace eq66() {
  return tf_to_ss({339.2, 0.0}, {1.0, 220.8, -390.8, -19250.0});
}

ResponseOptions options(ResponseInput input, double duration_s, double dt_s) {
  ResponseOptions o;
  o.input = input;
  o.duration_s = duration_s;
  o.dt_s = dt_s;
  return o;
}

TEST(Response, FirstOrderStepAndImpulseMatchTheClosedForm) {
  // G = k / (tau s + 1): step k (1 - exp(-t/tau)), impulse k/tau exp(-t/tau); both leave the 2 %
  // band at tau ln 50.
  const double k = 2.5, tau = 0.1;
  const StateSpace g = tf_to_ss({k}, {tau, 1.0});
  const auto step = continuous_response(g, options(ResponseInput::kStep, 1.0, 1e-4));
  const auto imp = continuous_response(g, options(ResponseInput::kImpulse, 1.0, 1e-4));
  ASSERT_EQ(step.y.size(), 10001u);
  for (std::size_t i = 0; i < step.y.size(); i += 137) {
    const double t = step.time_s[i];
    EXPECT_NEAR(step.y[i], k * (1.0 - std::exp(-t / tau)), 1e-12) << t;
    EXPECT_NEAR(imp.y[i], k / tau * std::exp(-t / tau), 1e-11) << t;
  }
  EXPECT_EQ(step.stability, Stability::kStable);
  EXPECT_NEAR(*step.final_value, k, 1e-12);
  EXPECT_NEAR(*step.settling_time_s, tau * std::log(50.0), 1e-6);
  EXPECT_NEAR(imp.peak, k / tau, 1e-12);
  EXPECT_EQ(imp.peak_time_s, 0.0);
  EXPECT_NEAR(*imp.final_value, 0.0, 0.0);
  EXPECT_NEAR(*imp.settling_time_s, tau * std::log(50.0), 1e-6);
  // A 5 % band: tau ln 20.
  auto o5 = options(ResponseInput::kStep, 1.0, 1e-4);
  o5.settle_band = 0.05;
  EXPECT_NEAR(*continuous_response(g, o5).settling_time_s, tau * std::log(20.0), 1e-6);
}

TEST(Response, SecondOrderUnderdampedPeakIsTheOvershootFormula) {
  // wn^2 / (s^2 + 2 zeta wn s + wn^2): step peak 1 + exp(-zeta pi / sqrt(1 - zeta^2)) at
  // pi / wd; impulse wn / sqrt(1 - zeta^2) exp(-zeta wn t) sin(wd t), peak at atan(wd / (zeta wn))
  // / wd.
  const double zeta = 0.3, wn = 10.0, wd = wn * std::sqrt(1.0 - zeta * zeta);
  const StateSpace g = tf_to_ss({wn * wn}, {1.0, 2.0 * zeta * wn, wn * wn});
  const double dt = 1e-4;
  const auto step = continuous_response(g, options(ResponseInput::kStep, 3.0, dt));
  EXPECT_NEAR(step.peak, 1.0 + std::exp(-zeta * std::numbers::pi / std::sqrt(1.0 - zeta * zeta)),
              1e-7);
  EXPECT_NEAR(step.peak_time_s, std::numbers::pi / wd, dt / 2 + 1e-12);
  EXPECT_NEAR(*step.final_value, 1.0, 1e-12);
  // The 2 % envelope estimate 4 / (zeta wn) = 1.33 s bounds it; the true last crossing is below.
  EXPECT_LT(*step.settling_time_s, 4.0 / (zeta * wn));
  EXPECT_GT(*step.settling_time_s, 0.8 * 4.0 / (zeta * wn));
  const auto imp = continuous_response(g, options(ResponseInput::kImpulse, 3.0, dt));
  const double tp = std::atan2(wd, zeta * wn) / wd;
  EXPECT_NEAR(imp.peak_time_s, tp, dt / 2 + 1e-12);
  EXPECT_NEAR(imp.peak,
              wn / std::sqrt(1.0 - zeta * zeta) * std::exp(-zeta * wn * tp) * std::sin(wd * tp),
              1e-6);
  EXPECT_EQ(imp.poles.size(), 2u);
}

TEST(Response, UnstableOpenLoopHasNoSettlingTime) {
  const auto r =
      continuous_response(tf_to_ss({1.0}, {1.0, -1.0}), options(ResponseInput::kStep, 2.0, 1e-3));
  EXPECT_EQ(r.stability, Stability::kUnstable);
  EXPECT_FALSE(r.settling_time_s.has_value());
  EXPECT_NEAR(r.peak, std::exp(2.0) - 1.0, 1e-9);  // y = e^t - 1
  // An integrator: marginal, no settling either.
  const auto i =
      continuous_response(tf_to_ss({1.0}, {1.0, 0.0}), options(ResponseInput::kStep, 1.0, 1e-3));
  EXPECT_EQ(i.stability, Stability::kMarginal);
  EXPECT_FALSE(i.settling_time_s.has_value());
}

TEST(Response, SampledLoopMatchesTheHandWrittenDifferenceEquation) {
  // Plant dy/dt = -a y + u + d, PI by fw::TustinPid at T, output applied at the sample instant:
  //   y[k+1] = phi y[k] + gamma (u[k] + d), phi = exp(-a T), gamma = (1 - phi) / a,
  // and between samples y(kT + s) = exp(-a s) y[k] + (1 - exp(-a s)) / a (u[k] + d).
  const double a = 3.0, T = 0.01;
  fw::TustinPidConfig c;
  c.kp = 4.0;
  c.ki = 20.0;
  c.kd = 0.0;  // relative degree one: a Tustin derivative's z = -1 pole would go unstable
  c.sample_time_s = T;
  const StateSpace plant = tf_to_ss({1.0}, {1.0, a});
  const StateSpace pid = tustin_pid_state_space(c);
  for (const auto input : {ResponseInput::kImpulse, ResponseInput::kStep}) {
    const auto r = sampled_loop_response(plant, pid, options(input, 2.0, T / 8));
    ASSERT_EQ(r.dt_s, T / 8);
    fw::TustinPid hand{c};
    const double d = input == ResponseInput::kStep ? 1.0 : 0.0;
    double y = input == ResponseInput::kImpulse ? 1.0 : 0.0;  // a Dirac: y jumps by B = 1
    for (std::size_t k = 0; k * 8 < r.y.size(); ++k) {
      const double u = hand.update(-y);
      EXPECT_NEAR(r.y[k * 8], y, 1e-12) << k;
      if (k * 8 + 3 < r.y.size()) {
        const double s = 3 * T / 8, e = std::exp(-a * s);
        EXPECT_NEAR(r.y[k * 8 + 3], e * y + (1.0 - e) / a * (u + d), 1e-12) << k;
      }
      const double phi = std::exp(-a * T);
      y = phi * y + (1.0 - phi) / a * (u + d);
    }
    EXPECT_EQ(r.stability, Stability::kStable);
    EXPECT_NEAR(*r.final_value, 0.0, 1e-12);  // the integrator rejects a constant d
    EXPECT_EQ(r.sample_time_s, T);
  }
}

TEST(Response, PidLoopEqualsTheClosedLoopTransferFunction) {
  // Plant 1 / (s + a), relative degree one (C B = 1): the ideal derivative's algebraic loop.
  // y/d = G / (1 + G C) = s / ((1 + Kd) s^2 + (a + Kp) s + Ki).
  const double a = 2.0;
  fw::TustinPidConfig c;
  c.kp = 5.0;
  c.ki = 30.0;
  c.kd = 0.2;
  const auto loop = continuous_response(pid_closed_loop(tf_to_ss({1.0}, {1.0, a}), c),
                                        options(ResponseInput::kImpulse, 2.0, 1e-4));
  const auto closed_form = continuous_response(tf_to_ss({1.0, 0.0}, {1.0 + c.kd, a + c.kp, c.ki}),
                                               options(ResponseInput::kImpulse, 2.0, 1e-4));
  ASSERT_EQ(loop.y.size(), closed_form.y.size());
  for (std::size_t i = 0; i < loop.y.size(); i += 97)
    EXPECT_NEAR(loop.y[i], closed_form.y[i], 1e-12);
  EXPECT_NEAR(loop.peak, 1.0 / (1.0 + c.kd), 1e-12);  // the state jump at 0+
  EXPECT_EQ(loop.poles.size(), 2u);                   // the integrator cancels the zero at s = 0
}

struct Seed002Case {
  const char* what;
  StateSpace plant;
  double paper_peak_rad;  // seed notes: computed on the continuous loop
};

void print(const char* what, const Response& r) {
  std::printf("%s: peak %.6f rad at %.5f s, settling (2 %% of peak) %s%.4f s, %s\n", what, r.peak,
              r.peak_time_s, r.settling_time_s ? "" : "none ", r.settling_time_s.value_or(0.0),
              to_string(r.stability));
}

TEST(Response, Seed002ClosedLoopImpulsePeaksOfPsi) {
  // e = -psi, u = PID(e) + d with the paper's Kp 109, Ki 3600, Kd 0.471; d a unit impulse.
  const Seed002Case cases[] = {
      {"eq. 57-58, motor 1", robot_paper_psi("two_wheeled_robot_paper.toml"), 0.580},
      {"eq. 57-58, motor 2", robot_paper_psi("two_wheeled_robot_paper_motor2.toml"), 0.125},
      {"eq. 66 as printed", eq66(), 0.649},
  };
  const fw::TustinPidConfig pid;
  for (const auto& c : cases) {
    const auto r = continuous_response(pid_closed_loop(c.plant, pid),
                                       options(ResponseInput::kImpulse, 3.0, 1e-5));
    print(c.what, r);
    EXPECT_NEAR(r.peak, c.paper_peak_rad, 0.0005) << c.what;
    EXPECT_EQ(r.stability, Stability::kStable) << c.what;
    ASSERT_TRUE(r.settling_time_s.has_value()) << c.what;
    EXPECT_LT(r.peak_time_s, *r.settling_time_s) << c.what;
  }
  // Eq. 66's loop by hand: 339.2 s / (den + 339.2 (Kd s^2 + Kp s + Ki)) after cancelling s.
  const double k = 339.2;
  const StateSpace by_hand =
      tf_to_ss({k, 0.0}, {1.0, 220.8 + k * pid.kd, -390.8 + k * pid.kp, -19250.0 + k * pid.ki});
  const auto h = continuous_response(by_hand, options(ResponseInput::kImpulse, 3.0, 1e-5));
  const auto r = continuous_response(pid_closed_loop(eq66(), pid),
                                     options(ResponseInput::kImpulse, 3.0, 1e-5));
  EXPECT_NEAR(h.peak, r.peak, 1e-9);
  EXPECT_NEAR(*h.settling_time_s, *r.settling_time_s, 1e-9);
}

TEST(Response, Seed002SampledLoopAt10msIsUnstableForBothMotors) {
  // The same loop sampled at 10 ms, eq. 71 applied at the sample instant (RobotDiscretePid.*).
  const fw::TustinPidConfig pid;
  const StateSpace c = tustin_pid_state_space(pid);
  for (const char* preset :
       {"two_wheeled_robot_paper.toml", "two_wheeled_robot_paper_motor2.toml"}) {
    const auto r = sampled_loop_response(robot_paper_psi(preset), c,
                                         options(ResponseInput::kImpulse, 0.5, 1e-4));
    print(preset, r);
    EXPECT_EQ(r.stability, Stability::kUnstable) << preset;
    EXPECT_FALSE(r.settling_time_s.has_value());
  }
  const auto m2 = sampled_loop_response(robot_paper_psi("two_wheeled_robot_paper_motor2.toml"), c,
                                        options(ResponseInput::kImpulse, 0.5, 1e-4));
  double most_negative = 0.0;
  for (const auto& p : m2.poles) most_negative = std::min(most_negative, p.real());
  EXPECT_NEAR(most_negative, -1.1338, 1e-3);
  const auto r66 = sampled_loop_response(eq66(), c, options(ResponseInput::kImpulse, 0.5, 1e-4));
  print("eq. 66 sampled", r66);
  EXPECT_EQ(r66.stability, Stability::kUnstable);
  // At 1 ms motor 1's loop is unstable by z = -1.0019 alone: the wheel angle and the integrator
  // (both at z = 1, cancelled) are not among the poles y sees, nor the held output's z = 0.
  fw::TustinPidConfig fast;
  fast.sample_time_s = 0.001;
  const auto m1 = sampled_loop_response(robot_paper_psi("two_wheeled_robot_paper.toml"),
                                        tustin_pid_state_space(fast),
                                        options(ResponseInput::kImpulse, 0.1, 1e-4));
  ASSERT_EQ(m1.poles.size(), 4u);
  int outside = 0;
  for (const auto& p : m1.poles) {
    EXPECT_GT(std::abs(p - 1.0), 1e-3) << p;
    outside += std::abs(p) > 1.0 ? 1 : 0;
  }
  EXPECT_EQ(outside, 1);
  EXPECT_EQ(m1.stability, Stability::kUnstable);
}

}  // namespace
}  // namespace hil::model
