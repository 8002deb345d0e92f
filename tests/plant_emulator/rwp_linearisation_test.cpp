// Numerical Jacobian of ReactionWheelPendulum::derivative at upright against the analytic
// linearisation from Tables 1-2 and against the paper's published model (seed 000 eq. 5-8).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <unsupported/Eigen/MatrixFunctions>

#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/rwp_linear_model.hpp"

namespace hil::plant {
namespace {

// Paper coordinates [theta, theta_dot, wheel_speed] -> plant state index.
constexpr std::size_t kPaperToState[3] = {0, 1, 3};

RwpLinearModel numerical_linearisation(const RwpParams& params) {
  const ReactionWheelPendulum plant{params};
  const Eigen::Vector4d upright = Eigen::Vector4d::Zero();
  constexpr double kH = 1e-6;
  RwpLinearModel m;
  for (std::size_t col = 0; col < 3; ++col) {
    Eigen::Vector4d dx = Eigen::Vector4d::Zero();
    dx[static_cast<Eigen::Index>(kPaperToState[col])] = kH;
    const Eigen::Vector4d df =
        (plant.derivative(upright + dx, 0.0, false) - plant.derivative(upright - dx, 0.0, false)) /
        (2.0 * kH);
    for (std::size_t row = 0; row < 3; ++row) {
      m.A(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(col)) =
          df[static_cast<Eigen::Index>(kPaperToState[row])];
    }
  }
  const double dv = 1e-3;  // V; the model is linear in V
  const Eigen::Vector4d dfdv =
      (plant.derivative(upright, dv, false) - plant.derivative(upright, -dv, false)) / (2.0 * dv);
  for (std::size_t row = 0; row < 3; ++row) {
    m.B(static_cast<Eigen::Index>(row)) =
        dfdv[static_cast<Eigen::Index>(kPaperToState[row])] * params.hbridge.supply_V;
  }
  return m;
}

std::string to_text(const RwpLinearModel& m) {
  std::string out;
  char line[160];
  for (Eigen::Index r = 0; r < 3; ++r) {
    std::snprintf(line, sizeof line, "  [%10.4f %10.4f %10.4f]   [%10.4f]\n", m.A(r, 0), m.A(r, 1),
                  m.A(r, 2), m.B(r));
    out += line;
  }
  return out;
}

void expect_close(const RwpLinearModel& actual, const RwpLinearModel& expected, double rel) {
  for (Eigen::Index r = 0; r < 3; ++r) {
    for (Eigen::Index c = 0; c < 3; ++c) {
      EXPECT_NEAR(actual.A(r, c), expected.A(r, c), rel * std::max(1.0, std::abs(expected.A(r, c))))
          << "A(" << r << "," << c << ")";
    }
    EXPECT_NEAR(actual.B(r), expected.B(r), rel * std::max(1.0, std::abs(expected.B(r))))
        << "B(" << r << ")";
  }
}

RwpParams paper_simplification() {
  RwpParams p;
  p.motor_speed_relative = false;
  return p;
}

TEST(RwpLinearisation, UprightIsAnEquilibrium) {
  const ReactionWheelPendulum plant{RwpParams{}};
  EXPECT_EQ(plant.derivative(Eigen::Vector4d::Zero(), 0.0, false), Eigen::Vector4d::Zero());
}

TEST(RwpLinearisation, NumericalJacobianMatchesAnalyticModel) {
  for (const bool relative : {true, false}) {
    RwpParams p;
    p.motor_speed_relative = relative;
    expect_close(numerical_linearisation(p), rwp_linear_model(p), 1e-7);
  }
}

TEST(RwpLinearisation, WheelAngleDoesNotEnterTheDynamics) {
  const ReactionWheelPendulum plant{RwpParams{}};
  const Eigen::Vector4d x(0.1, 0.2, 0.0, 3.0);
  const Eigen::Vector4d shifted(0.1, 0.2, 123.0, 3.0);
  EXPECT_EQ(plant.derivative(x, 5.0, false), plant.derivative(shifted, 5.0, false));
}

// With the paper's absolute-speed simplification the Jacobian has the published structure.
TEST(RwpLinearisation, PaperSimplificationReproducesPublishedSignsAndInputColumn) {
  const RwpLinearModel ours = numerical_linearisation(paper_simplification());
  const RwpLinearModel published = rwp_published_linear_model();
  std::printf("Table-derived, absolute wheel speed (paper's simplification):\n%s",
              to_text(ours).c_str());
  std::printf("As published (seed 000 eq. 5-8):\n%s", to_text(published).c_str());

  EXPECT_GT(ours.A(1, 0), 0.0);  // gravity destabilises
  EXPECT_LT(ours.B(1), 0.0);     // positive voltage pushes the body back...
  EXPECT_GT(ours.B(2), 0.0);     // ...and spins the wheel up
  EXPECT_NEAR(ours.A(1, 0), 41.5995, 1e-4);
  EXPECT_NEAR(ours.A(1, 1), -0.0792, 1e-4);
  EXPECT_EQ(ours.A(2, 1), 0.0);  // no theta_dot coupling in the simplification
  // B follows from the tables (seed notes: -47.30, 440.20), within 0.1 % of the published values.
  EXPECT_NEAR(ours.B(1), -47.30, 0.01);
  EXPECT_NEAR(ours.B(2), 440.20, 0.01);
  EXPECT_NEAR(ours.B(1), published.B(1), 1e-3 * std::abs(published.B(1)));
  EXPECT_NEAR(ours.B(2), published.B(2), 1e-3 * std::abs(published.B(2)));
}

// Seed-notes inconsistency: the published third column of A is 1.3046x what Tables 1-2 give.
TEST(RwpLinearisation, PublishedThirdColumnIsInconsistentWithTables) {
  const RwpLinearModel ours = numerical_linearisation(paper_simplification());
  const RwpLinearModel published = rwp_published_linear_model();
  EXPECT_NEAR(ours.A(1, 2), 5.503, 1e-3);
  EXPECT_NEAR(ours.A(2, 2), -51.21, 1e-2);
  EXPECT_NEAR(published.A(1, 2) / ours.A(1, 2), 1.3046, 1e-4);
  EXPECT_NEAR(published.A(2, 2) / ours.A(2, 2), 1.3046, 1e-4);
  // The rest of A agrees with the tables to the printed 4 decimals.
  EXPECT_NEAR(published.A(1, 0), ours.A(1, 0), 1e-4);
  EXPECT_NEAR(published.A(1, 1), ours.A(1, 1), 1e-4);
}

// The physical model: back-emf and friction act on w_w - th_d, so the damping c also couples the
// pendulum rate: A(2,2) gains -c/J_p and A(3,2) becomes +c/J_w. Nothing else changes.
TEST(RwpLinearisation, RelativeSpeedAddsThetaDotCoupling) {
  const RwpLinearModel relative = numerical_linearisation(RwpParams{});
  const RwpLinearModel absolute = numerical_linearisation(paper_simplification());
  std::printf("Table-derived, wheel speed relative to the body (physical model):\n%s",
              to_text(relative).c_str());

  const double c_over_jp = absolute.A(1, 2);   // c / J_p
  const double c_over_jw = -absolute.A(2, 2);  // c / J_w
  EXPECT_NEAR(relative.A(1, 1), absolute.A(1, 1) - c_over_jp, 1e-6);
  EXPECT_NEAR(relative.A(2, 1), c_over_jw, 1e-6);
  EXPECT_NEAR(relative.A(1, 1), -5.5822, 1e-4);
  EXPECT_NEAR(relative.A(2, 1), 51.2101, 1e-4);
  for (Eigen::Index r = 0; r < 3; ++r) {
    for (Eigen::Index c = 0; c < 3; ++c) {
      if ((r == 1 && c == 1) || (r == 2 && c == 1)) continue;
      EXPECT_NEAR(relative.A(r, c), absolute.A(r, c), 1e-7) << "A(" << r << "," << c << ")";
    }
    EXPECT_NEAR(relative.B(r), absolute.B(r), 1e-7);
  }
}

// Zero-order-hold discretisation: [Phi Gamma; 0 1] = exp([A B; 0 0] T).
std::pair<Eigen::Matrix3d, Eigen::Vector3d> zoh(const RwpLinearModel& m, double period_s) {
  Eigen::Matrix4d augmented = Eigen::Matrix4d::Zero();
  augmented.topLeftCorner<3, 3>() = m.A * period_s;
  augmented.topRightCorner<3, 1>() = m.B * period_s;
  const Eigen::Matrix4d e = augmented.exp();
  return {e.topLeftCorner<3, 3>(), e.topRightCorner<3, 1>()};
}

// The published discrete model (eq. 7-8, T_s = 5 ms) is the ZOH of the published A, B: the paper
// designed its LQR on the inconsistent A, so "as published" must mean A, B as printed.
TEST(RwpLinearisation, PublishedDiscreteModelIsZohOfPublishedContinuousModel) {
  const auto [phi, gamma] = zoh(rwp_published_linear_model(), 0.005);
  Eigen::Matrix3d published_phi;
  published_phi << 1.0005, 0.0050, 0.0001,  //
      0.2080, 1.0001, 0.0305,               //
      0.0, 0.0, 0.7160;
  const Eigen::Vector3d published_gamma(-0.0005, -0.2011, 1.8714);
  EXPECT_LT((phi - published_phi).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-9);
  EXPECT_LT((gamma - published_gamma).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-9);
  // The table-derived model discretises differently where the third column matters.
  const auto [table_phi, table_gamma] = zoh(numerical_linearisation(paper_simplification()), 0.005);
  EXPECT_GT(std::abs(table_phi(2, 2) - published_phi(2, 2)), 0.05);
  std::printf("ZOH at 5 ms, table-derived absolute: Phi(3,3) = %.4f, Gamma = [%.4f %.4f %.4f]\n",
              table_phi(2, 2), table_gamma(0), table_gamma(1), table_gamma(2));
}

}  // namespace
}  // namespace hil::plant
