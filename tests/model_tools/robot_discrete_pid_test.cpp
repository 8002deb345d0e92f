// Seed 002's claim that the second motor (Table 5) stabilises the robot under its PID, checked on
// the paper's own linear model (eq. 57-58) with its own controller (eq. 68, discretised as eq. 71):
// closed-loop poles of the sampled loop (ZOH plant, PID output applied at the sample instant and
// held), beside the continuous loop the paper simulated. docs/models.md discusses the numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <Eigen/Eigenvalues>

#include "hil/fw/tustin_pid.hpp"
#include "hil/model/c2d.hpp"
#include "hil/model/response.hpp"
#include "hil/plant/two_wheeled_robot.hpp"
#include "hil/plant/two_wheeled_robot_config.hpp"

namespace hil::model {
namespace {

const std::filesystem::path kPresets = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";

plant::RobotLinearModel paper_model(const char* preset) {
  return plant::two_wheeled_robot_paper_linear_model(
      plant::load_two_wheeled_robot_params(kPresets / preset));
}

plant::RobotLinearModel own_model(const char* preset) {
  return plant::two_wheeled_robot_linear_model(
      plant::load_two_wheeled_robot_params(kPresets / preset));
}

struct Poles {
  std::vector<std::complex<double>> z;  // without the two structural poles at z = 1
  int at_one = 0;                       // those: wheel angle (theta is cyclic) and the PID
                                        // integrator, which cancels the zero of psi/U at s = 0
  double max_abs() const {
    double m = 0.0;
    for (const auto& p : z) m = std::max(m, std::abs(p));
    return m;
  }
  double most_negative_real() const {
    double m = 0.0;
    for (const auto& p : z) m = std::min(m, p.real());
    return m;
  }
};

// Sampled loop (hil::model::sampled_loop, also behind `hil-model response --ts`): plant
// x[n+1] = Phi x[n] + Gamma u applied over the period, measurement psi[n] (ideal), e = -psi, PID
// of eq. 71 (fw::TustinPid's coefficients), the output applied delay_fraction * T after the sample
// instant (0: at once, as in the paper and hil-model sim) and held until the next one is applied.
Poles sampled_loop_poles(const plant::RobotLinearModel& m, double sample_time_s,
                         double delay_fraction = 0.0) {
  fw::TustinPidConfig pid_config;  // the paper's Kp 109, Ki 3600, Kd 0.471
  pid_config.sample_time_s = sample_time_s;
  StateSpace psi{m.A, m.B, Eigen::MatrixXd::Zero(1, 4), Eigen::MatrixXd::Zero(1, 1), 0.0};
  psi.C(0, plant::TwoWheeledRobot::kPsi) = 1.0;
  const StateSpace cl = sampled_loop(psi, tustin_pid_state_space(pid_config), delay_fraction);
  Poles poles;
  const Eigen::VectorXcd ev = cl.A.eigenvalues();
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (std::abs(ev[i] - 1.0) < 1e-6) {
      ++poles.at_one;
    } else {
      poles.z.push_back(ev[i]);
    }
  }
  return poles;
}

// Continuous loop the paper simulated (Fig. 15, 17): u = -(Kp psi + Ki int psi + Kd psi_d), the
// derivative taken from the state. Largest real part, without the structural pole at s = 0.
double continuous_loop_max_real_part(const plant::RobotLinearModel& m) {
  const fw::TustinPidConfig c;
  Eigen::MatrixXd cl = Eigen::MatrixXd::Zero(5, 5);
  Eigen::RowVectorXd k = Eigen::RowVectorXd::Zero(5);
  k(plant::TwoWheeledRobot::kPsi) = c.kp;
  k(plant::TwoWheeledRobot::kPsiDot) = c.kd;
  k(4) = c.ki;
  cl.topLeftCorner(4, 4) = m.A;
  cl.topRows(4) -= m.B * k;
  cl(4, plant::TwoWheeledRobot::kPsi) = 1.0;
  const Eigen::VectorXcd ev = cl.eigenvalues();
  double worst = -1e300;
  int at_zero = 0;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (std::abs(ev[i]) < 1e-6) {
      ++at_zero;
    } else {
      worst = std::max(worst, ev[i].real());
    }
  }
  EXPECT_EQ(at_zero, 2);  // wheel angle, and the integrator cancelling the zero at s = 0
  return worst;
}

// psi/U of the ZOH plant at z = -1 (the Nyquist frequency).
double nyquist_gain(const plant::RobotLinearModel& m, double sample_time_s) {
  const auto d = c2d_zoh(m.A, m.B, sample_time_s);
  const Eigen::MatrixXd minus_one = -Eigen::MatrixXd::Identity(4, 4) - d.Phi;
  return (minus_one.partialPivLu().solve(d.Gamma))(plant::TwoWheeledRobot::kPsi, 0);
}

TEST(RobotDiscretePid, PapersContinuousLoopIsStableWithBothMotors) {
  // What the paper's Fig. 15 and 17 show: the continuous PID loop on eq. 57-58 is stable.
  const double m1 = continuous_loop_max_real_part(paper_model("two_wheeled_robot_paper.toml"));
  const double m2 =
      continuous_loop_max_real_part(paper_model("two_wheeled_robot_paper_motor2.toml"));
  std::printf("continuous PID loop, largest real part: motor 1 %.4f, motor 2 %.4f 1/s\n", m1, m2);
  EXPECT_LT(m1, -1.0);
  EXPECT_LT(m2, -1.0);
}

TEST(RobotDiscretePid, Eq71OnThePapersMotor2ModelHasAnUnstablePoleNearMinusOne) {
  // The paper's own model with Table 5's motor, its own PID as eq. 71, T = 10 ms (the paper gives
  // no T; the firmware's default), output applied at the sample instant.
  const auto m = paper_model("two_wheeled_robot_paper_motor2.toml");
  const Poles p = sampled_loop_poles(m, 0.01);
  std::printf("eq. 71, T = 10 ms, paper model motor 2: poles");
  for (const auto& z : p.z) std::printf(" (%.4f%+.4fi)", z.real(), z.imag());
  std::printf("\n");
  EXPECT_EQ(p.at_one, 2);
  EXPECT_NEAR(p.most_negative_real(), -1.1338, 1e-3);  // |z| > 1: alternating, growing
  // Every other pole is inside the unit circle: the slow pair at 0.9243 +- 0.1761i (|z| 0.941).
  int outside = 0;
  for (const auto& z : p.z) outside += std::abs(z) > 1.0 ? 1 : 0;
  EXPECT_EQ(outside, 1);

  // The mechanism: the Tustin derivative puts a controller pole at z = -1, where its gain is
  // infinite; the closed-loop pole leaves it at z ~ -1 + (4 Kd / T) G(-1), and the ZOH plant's
  // Nyquist gain G(-1) is negative (the back-emf makes psi_d follow U at once: psi/U ~ k s /
  // (s^2 - w^2) below the 34285 1/s mode), so the pole moves outside, at about -1 - 2 Kd k
  // whatever T.
  const double predicted = -1.0 + 4.0 * 0.471 / 0.01 * nyquist_gain(m, 0.01);
  EXPECT_LT(nyquist_gain(m, 0.01), 0.0);
  EXPECT_NEAR(predicted, p.most_negative_real(), 0.02);
}

TEST(RobotDiscretePid, Motor2LoopIsUnstableAtEverySampleTimeWithoutDelay) {
  const auto paper2 = paper_model("two_wheeled_robot_paper_motor2.toml");
  const auto own2 = own_model("two_wheeled_robot_motor2.toml");
  const auto paper1 = paper_model("two_wheeled_robot_paper.toml");
  for (const double t : {0.001, 0.002, 0.005, 0.01, 0.02}) {
    const Poles a = sampled_loop_poles(paper2, t), b = sampled_loop_poles(own2, t),
                c = sampled_loop_poles(paper1, t);
    std::printf(
        "T = %4.1f ms: max |z| paper model motor 2 %.4f, own model motor 2 %.4f, paper model "
        "motor 1 %.4f\n",
        t * 1e3, a.max_abs(), b.max_abs(), c.max_abs());
    EXPECT_LT(a.most_negative_real(), -1.1) << t;
    EXPECT_LT(b.most_negative_real(), -1.09) << t;
    EXPECT_GT(c.max_abs(), 1.0) << t;  // motor 1 too (the paper's Fig. 16: it falls)
  }
}

TEST(RobotDiscretePid, Motor2LoopIsStableWithALateOutput) {
  // The same loop with the output applied later in the period: from about half a period on, the
  // delay turns G(-1) positive and the loop is stable. The paper's PIC18 spends part of the period
  // on I2C reads and trigonometry but the paper states neither T nor the latency.
  const auto paper2 = paper_model("two_wheeled_robot_paper_motor2.toml");
  const auto own2 = own_model("two_wheeled_robot_motor2.toml");
  const auto paper1 = paper_model("two_wheeled_robot_paper.toml");
  for (const double alpha : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const Poles a = sampled_loop_poles(paper2, 0.01, alpha);
    const Poles b = sampled_loop_poles(own2, 0.01, alpha);
    const Poles c = sampled_loop_poles(paper1, 0.01, alpha);
    std::printf(
        "T = 10 ms, output %.2f T late: max |z| motor 2 paper model %.4f, own model %.4f; motor 1 "
        "paper model %.4f\n",
        alpha, a.max_abs(), b.max_abs(), c.max_abs());
    EXPECT_EQ(a.at_one, 2);
    if (alpha <= 0.25) {
      EXPECT_GT(a.max_abs(), 1.05);
      EXPECT_GT(b.max_abs(), 1.05);
    }
    if (alpha >= 0.75) {
      EXPECT_LT(a.max_abs(), 0.97);
      EXPECT_LT(b.max_abs(), 0.97);
    }
  }
}

}  // namespace
}  // namespace hil::model
