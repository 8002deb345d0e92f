#include <gtest/gtest.h>

#include "hil/soak/linear_fit.hpp"

using hil::soak::fit_line;

TEST(LinearFit, RecoversAnExactLine) {
  std::vector<double> x, y;
  for (int i = 0; i < 50; ++i) {
    x.push_back(1000.0 + i * 0.5);  // offset x: the centred sums must not lose precision
    y.push_back(3.0 - 2.5 * x.back());
  }
  const auto f = fit_line(x, y);
  EXPECT_EQ(f.points, 50u);
  EXPECT_NEAR(f.slope, -2.5, 1e-9);
  EXPECT_NEAR(f.intercept, 3.0, 1e-6);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
}

TEST(LinearFit, LeastSquaresOfNoisyPoints) {
  // y = 1 + 2x with residuals +1, -1, -1, +1: symmetric, so the fit is exact in slope.
  const auto f = fit_line({0, 1, 2, 3}, {2, 2, 4, 8});
  EXPECT_NEAR(f.slope, 2.0, 1e-12);
  EXPECT_NEAR(f.intercept, 1.0, 1e-12);
  EXPECT_LT(f.r_squared, 1.0);
  EXPECT_GT(f.r_squared, 0.7);
}

TEST(LinearFit, DegenerateInputs) {
  EXPECT_EQ(fit_line({}, {}).slope, 0.0);
  EXPECT_EQ(fit_line({5}, {7}).intercept, 7.0);
  const auto flat = fit_line({1, 1, 1}, {1, 2, 3});  // all x equal: no slope
  EXPECT_EQ(flat.slope, 0.0);
  EXPECT_EQ(fit_line({0, 1, 2}, {4, 4, 4}).r_squared, 0.0);
  EXPECT_THROW(fit_line({0, 1}, {0}), std::invalid_argument);
}
