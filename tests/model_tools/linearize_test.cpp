// Numerical linearisation against the analytic Jacobians.
#include <gtest/gtest.h>

#include <vector>

#include "hil/model/linearize.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/rwp_linear_model.hpp"

namespace hil::model {
namespace {

TEST(Linearize, RwpMatchesTheAnalyticJacobian) {
  for (const bool relative : {true, false}) {
    plant::RwpParams p;
    p.motor_speed_relative = relative;
    plant::ReactionWheelPendulum rwp{p};
    const auto lin = linearize(rwp, std::vector<double>(4, 0.0), std::vector<double>(1, 0.0));
    const auto analytic = plant::rwp_linear_model(p);
    // Paper coordinates: drop the wheel angle (index 2).
    const int keep[3] = {0, 1, 3};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(lin.A(keep[i], keep[j]), analytic.A(i, j), 1e-7) << i << j;
      }
      EXPECT_NEAR(lin.B(keep[i], 0), analytic.B(i), 1e-7);
    }
    EXPECT_LT(lin.max_error_estimate, 1e-6);
    EXPECT_LT(lin.f0.cwiseAbs().maxCoeff(), 1e-15);  // upright is an equilibrium
  }
}

TEST(Linearize, RejectsWrongSizes) {
  plant::ReactionWheelPendulum rwp{plant::RwpParams{}};
  EXPECT_THROW(linearize(rwp, std::vector<double>(3, 0.0), std::vector<double>(1, 0.0)),
               std::invalid_argument);
}

TEST(Linearize, NonSmoothPointIsReported) {
  // A bridge dead zone at exactly the operating duty: the derivative with respect to the duty
  // does not exist there.
  plant::RwpParams p;
  p.hbridge.dead_zone_duty = 0.1;
  plant::ReactionWheelPendulum rwp{p};
  EXPECT_THROW(linearize(rwp, std::vector<double>(4, 0.0), std::vector<double>{0.1}, 1e-4, 1e-6),
               std::runtime_error);
}

}  // namespace
}  // namespace hil::model
