// ZOH and discrete LQR against the published seed-000 design.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "hil/model/c2d.hpp"
#include "hil/model/dlqr.hpp"
#include "hil/plant/rwp_linear_model.hpp"

namespace hil::model {
namespace {

TEST(C2d, PublishedRwpModelGivesThePublishedPhiGammaTo4Decimals) {
  const auto m = plant::rwp_published_linear_model();
  const auto d = c2d_zoh(m.A, m.B, 0.005);
  Eigen::Matrix3d phi;
  phi << 1.0005, 0.0050, 0.0001, 0.2080, 1.0001, 0.0305, 0, 0, 0.7160;
  const Eigen::Vector3d gamma(-0.0005, -0.2011, 1.8714);
  EXPECT_LE((d.Phi - phi).cwiseAbs().maxCoeff(), 0.5e-4) << d.Phi;
  EXPECT_LE((d.Gamma - gamma).cwiseAbs().maxCoeff(), 0.5e-4) << d.Gamma;
}

TEST(C2d, ScalarSystemHasTheClosedForm) {
  Eigen::MatrixXd A(1, 1), B(1, 1);
  A << -2.0;
  B << 3.0;
  const auto d = c2d_zoh(A, B, 0.1);
  EXPECT_NEAR(d.Phi(0, 0), std::exp(-0.2), 1e-15);
  EXPECT_NEAR(d.Gamma(0, 0), 3.0 / 2.0 * (1 - std::exp(-0.2)), 1e-15);
  EXPECT_THROW(c2d_zoh(A, B, 0.0), std::invalid_argument);
}

TEST(Dlqr, PublishedDesignWithin0p1Percent) {
  const auto m = plant::rwp_published_linear_model();
  const auto d = c2d_zoh(m.A, m.B, 0.005);
  const Eigen::Matrix3d Q = Eigen::Vector3d(100, 1, 1).asDiagonal();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  const auto res = dlqr(d.Phi, d.Gamma, Q, R);
  const Eigen::RowVector3d published(-55.4067, -8.5226, -0.5919);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(res.K(0, i) / published(i), 1.0, 1e-3) << res.K;
  }
  EXPECT_LT(res.riccati_residual, 1e-12);
  for (Eigen::Index i = 0; i < res.closed_loop_poles.size(); ++i) {
    EXPECT_LT(std::abs(res.closed_loop_poles(i)), 1.0);
  }
}

TEST(Dlqr, ScalarRiccatiHasTheClosedForm) {
  // x+ = a x + b u, q, r: p = q + a^2 p r / (r + b^2 p) -> quadratic in p.
  const double a = 1.2, b = 0.5, q = 2.0, r = 0.3;
  Eigen::MatrixXd Phi(1, 1), Gamma(1, 1), Q(1, 1), R(1, 1);
  Phi << a;
  Gamma << b;
  Q << q;
  R << r;
  const auto res = dlqr(Phi, Gamma, Q, R);
  // b^2 p^2 + (r - a^2 r - q b^2) p - q r = 0
  const double A2 = b * b, B1 = r - a * a * r - q * b * b, C0 = -q * r;
  const double p = (-B1 + std::sqrt(B1 * B1 - 4 * A2 * C0)) / (2 * A2);
  EXPECT_NEAR(res.P(0, 0), p, 1e-12 * p);
  EXPECT_NEAR(res.K(0, 0), b * p * a / (r + b * b * p), 1e-12);
}

TEST(Dlqr, UnstabilisableSystemIsReported) {
  Eigen::MatrixXd Phi(2, 2), Gamma(2, 1);
  Phi << 2.0, 0.0, 0.0, 0.5;
  Gamma << 0.0, 1.0;  // the unstable mode cannot be reached
  EXPECT_THROW(dlqr(Phi, Gamma, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)),
               std::runtime_error);
}

}  // namespace
}  // namespace hil::model
