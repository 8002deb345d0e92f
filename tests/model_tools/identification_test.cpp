// ARX and ARMAX identification checked on data generated from known polynomials with white
// noise: parameters within their estimated standard deviations over several seeds, the true
// orders picked by AIC, ARMAX converging from a poor start, the criteria's definitions, and bad
// data refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "hil/model/armax.hpp"
#include "hil/model/arx.hpp"
#include "hil/model/identification.hpp"
#include "hil/model/model_criteria.hpp"

namespace hil::model {
namespace {

// A y = B u + C e with u a random binary signal (+-1) and e Gaussian (sigma): MATLAB's
// polynomial convention (A, C with their leading 1, B with nk leading zeros).
IoData generate(const std::vector<double>& A, const std::vector<double>& B,
                const std::vector<double>& C, double sigma, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::bernoulli_distribution coin(0.5);
  IoData d;
  d.sample_time_s = 0.01;
  d.u.resize(n);
  d.y.resize(n);
  Eigen::VectorXd e(n);
  for (int t = 0; t < n; ++t) {
    d.u(t) = coin(rng) ? 1.0 : -1.0;
    e(t) = noise(rng);
    double v = 0.0;
    for (std::size_t i = 1; i < A.size(); ++i)
      v -= t >= static_cast<int>(i) ? A[i] * d.y(t - static_cast<int>(i)) : 0.0;
    for (std::size_t j = 0; j < B.size(); ++j)
      v += t >= static_cast<int>(j) ? B[j] * d.u(t - static_cast<int>(j)) : 0.0;
    for (std::size_t k = 0; k < C.size(); ++k)
      v += t >= static_cast<int>(k) ? C[k] * e(t - static_cast<int>(k)) : 0.0;
    d.y(t) = v;
  }
  return d;
}

const std::vector<double> kA{1.0, -1.5, 0.7};  // poles 0.75 +- 0.37i
const std::vector<double> kB{0.0, 1.0, 0.5};   // nk = 1
const std::vector<double> kC{1.0, -0.6, 0.2};

// How many of the estimates lie within 2 and within 3 standard deviations of the truth.
struct Coverage {
  int within2 = 0, within3 = 0, total = 0;
};

void count(Coverage& c, const std::vector<double>& est, const std::vector<double>& sd,
           const std::vector<double>& truth) {
  ASSERT_EQ(est.size(), truth.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    if (sd[i] == 0.0) {  // the fixed entries: exactly as the convention says
      EXPECT_EQ(est[i], truth[i]);
      continue;
    }
    const double z = std::abs(est[i] - truth[i]) / sd[i];
    c.within2 += z < 2.0 ? 1 : 0;
    c.within3 += z < 3.0 ? 1 : 0;
    ++c.total;
  }
}

TEST(Arx, RecoversKnownPolynomialsWithinTheirStandardDeviations) {
  Coverage c;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const IoData d = generate(kA, kB, {1.0}, 0.1, 1000, seed);
    const auto m = estimate_arx(d, {2, 2, 0, 1});
    count(c, m.A, standard_deviations(m, 'A'), kA);
    count(c, m.B, standard_deviations(m, 'B'), kB);
    EXPECT_NEAR(m.noise_variance, 0.01, 0.002);
  }
  std::printf("ARX221 over 20 seeds: %d of %d parameters within 2 sd, %d within 3 sd\n", c.within2,
              c.total, c.within3);
  EXPECT_GE(c.within2, c.total * 85 / 100);  // 95 % expected
  EXPECT_GE(c.within3, c.total * 97 / 100);  // 99.7 % expected
}

TEST(Arx, StandardDeviationsMatchTheSpreadOverSeeds) {
  std::vector<double> a1;
  double sd_sum = 0.0;
  const int seeds = 40;
  for (int seed = 100; seed < 100 + seeds; ++seed) {
    const auto m =
        estimate_arx(generate(kA, kB, {1.0}, 0.1, 1000, static_cast<unsigned>(seed)), {2, 2, 0, 1});
    a1.push_back(m.A[1]);
    sd_sum += standard_deviations(m, 'A')[1];
  }
  double mean = 0.0, var = 0.0;
  for (double v : a1) mean += v / seeds;
  for (double v : a1) var += (v - mean) * (v - mean) / (seeds - 1);
  const double spread = std::sqrt(var), predicted = sd_sum / seeds;
  std::printf("a1: spread over seeds %.4g, mean estimated sd %.4g\n", spread, predicted);
  EXPECT_NEAR(spread / predicted, 1.0, 0.3);
  EXPECT_NEAR(mean, kA[1], 3.0 * predicted / std::sqrt(seeds));
}

TEST(Arx, AicPicksTheTrueOrders) {
  int right = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const IoData d = generate(kA, kB, {1.0}, 0.1, 1000, seed);
    IdentifyRequest r;
    r.na = {1, 4};
    r.nb = {1, 4};
    const auto models = identify(d, IoData{}, r);
    ASSERT_EQ(models.size(), 16u);
    const auto& best = models[best_by_aic(models)].model.orders;
    right += best.na == 2 && best.nb == 2 ? 1 : 0;
  }
  std::printf("AIC picked arx221 in %d of 10 seeds\n", right);
  EXPECT_GE(right, 8);
}

TEST(Arx, NoiseFreeDataGivesTheExactPolynomials) {
  const auto m = estimate_arx(generate(kA, kB, {1.0}, 0.0, 300, 7), {2, 2, 0, 1});
  for (std::size_t i = 0; i < kA.size(); ++i) EXPECT_NEAR(m.A[i], kA[i], 1e-12);
  for (std::size_t i = 0; i < kB.size(); ++i) EXPECT_NEAR(m.B[i], kB[i], 1e-12);
  const IoData d = generate(kA, kB, {1.0}, 0.0, 300, 8);
  EXPECT_NEAR(fit_percent(d.y, simulate(m, d), 2), 100.0, 1e-8);
}

TEST(Arx, ASingularRegressionIsRefused) {
  IoData d = generate(kA, kB, {1.0}, 0.1, 500, 3);
  d.u.setConstant(1.0);
  d.u(0) = 0.0;  // not constant, but a step excites too little for nb = 4 beside na = 4
  d.y = Eigen::VectorXd::Zero(500);
  d.y(3) = 1.0;
  EXPECT_THROW((void)estimate_arx(d, {4, 4, 0, 1}), std::invalid_argument);
  IoData constant = generate(kA, kB, {1.0}, 0.1, 500, 3);
  constant.u.setConstant(0.5);
  try {
    (void)estimate_arx(constant, {2, 2, 0, 1});
    ADD_FAILURE() << "a constant input was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("constant"), std::string::npos) << e.what();
  }
  IoData nan = generate(kA, kB, {1.0}, 0.1, 500, 3);
  nan.y(10) = std::nan("");
  EXPECT_THROW((void)estimate_arx(nan, {2, 2, 0, 1}), std::invalid_argument);
  EXPECT_THROW((void)estimate_arx(generate(kA, kB, {1.0}, 0.1, 15, 3), {2, 2, 0, 1}),
               std::invalid_argument);
}

TEST(Armax, RecoversKnownPolynomialsWithinTheirStandardDeviations) {
  Coverage c;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const IoData d = generate(kA, kB, kC, 0.1, 1500, seed);
    const auto r = estimate_armax(d, {2, 2, 2, 1});
    EXPECT_TRUE(r.report.converged) << r.report.stop_reason;
    EXPECT_LE(r.report.final_loss, r.report.start_loss);
    count(c, r.model.A, standard_deviations(r.model, 'A'), kA);
    count(c, r.model.B, standard_deviations(r.model, 'B'), kB);
    count(c, r.model.C, standard_deviations(r.model, 'C'), kC);
  }
  std::printf("ARMAX2221 over 10 seeds: %d of %d within 2 sd, %d within 3 sd\n", c.within2, c.total,
              c.within3);
  EXPECT_GE(c.within2, c.total * 85 / 100);
  EXPECT_GE(c.within3, c.total * 95 / 100);
}

TEST(Armax, ConvergesFromAPoorStartToTheSameMinimum) {
  const IoData d = generate(kA, kB, kC, 0.1, 1500, 42);
  const auto good = estimate_armax(d, {2, 2, 2, 1});
  ArmaxOptions poor;
  poor.start = Eigen::VectorXd::Zero(6);  // A = 1, B = 0, C = 1
  const auto from_zero = estimate_armax(d, {2, 2, 2, 1}, poor);
  std::printf("ARMAX from zero: %d iterations (%s), loss %.6g -> %.6g; from Hannan-Rissanen %d\n",
              from_zero.report.iterations, from_zero.report.stop_reason.c_str(),
              from_zero.report.start_loss, from_zero.report.final_loss, good.report.iterations);
  EXPECT_TRUE(from_zero.report.converged) << from_zero.report.stop_reason;
  EXPECT_GT(from_zero.report.start_loss, 10.0 * from_zero.report.final_loss);
  EXPECT_NEAR(from_zero.report.final_loss, good.report.final_loss, 1e-6 * good.report.final_loss);
  for (Eigen::Index i = 0; i < 6; ++i)
    EXPECT_NEAR(from_zero.model.theta(i), good.model.theta(i), 1e-4);
  EXPECT_TRUE(roots_inside_unit_circle(from_zero.model.C));
}

TEST(Armax, BeatsArxOnColouredNoiseAndItsResidualsAreWhite) {
  const IoData est = generate(kA, kB, kC, 0.1, 1000, 5);
  const IoData val = generate(kA, kB, kC, 0.1, 500, 6);
  IdentifyRequest arx, armax;
  armax.armax = true;
  armax.nc = {2, 2};
  const auto a = identify(est, val, arx).front();
  const auto m = identify(est, val, armax).front();
  std::printf("coloured noise: arx221 FIT1 val %.2f %% white %d; armax2221 %.2f %% white %d\n",
              a.validation->fit_one_step_percent, a.validation->whiteness.passed ? 1 : 0,
              m.validation->fit_one_step_percent, m.validation->whiteness.passed ? 1 : 0);
  EXPECT_FALSE(a.estimation.whiteness.passed);  // C = 1 leaves the colour in the residuals
  EXPECT_TRUE(m.estimation.whiteness.passed);
  EXPECT_TRUE(m.estimation.independence.passed);
  EXPECT_GT(m.validation->fit_one_step_percent, a.validation->fit_one_step_percent);
  EXPECT_LT(m.criteria.aic, a.criteria.aic);
}

TEST(ModelCriteria, DefinitionsAsMatlabs) {
  const auto c = information_criteria(2.0, 100, 4);  // V = 0.02
  EXPECT_DOUBLE_EQ(c.loss, 0.02);
  EXPECT_NEAR(c.fpe, 0.02 * 1.04 / 0.96, 1e-15);
  EXPECT_NEAR(c.naic, std::log(0.02) + 0.08, 1e-14);
  EXPECT_NEAR(c.aic, 100 * std::log(0.02) + 8 + 100 * (std::log(2 * M_PI) + 1), 1e-10);
  Eigen::VectorXd y(4), ym(4);
  y << 1, 2, 3, 4;
  ym << 1, 2, 3, 5;  // |y - ym| = 1, |y - mean| = sqrt(5)
  EXPECT_NEAR(fit_percent(y, ym, 0), 100.0 * (1.0 - 1.0 / std::sqrt(5.0)), 1e-12);
  EXPECT_NEAR(chi_square_quantile_99(25), 44.314, 0.1);  // tables: 44.314
  EXPECT_NEAR(chi_square_quantile_99(10), 23.209, 0.1);
}

TEST(ModelCriteria, WhiteNoisePassesAndAnAr1SequenceFails) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  int white_passed = 0;
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd w(1000), u(1000);
    for (Eigen::Index i = 0; i < 1000; ++i) {
      w(i) = n(rng);
      u(i) = n(rng);
    }
    white_passed += residual_whiteness(w, 0, 25).passed && input_independence(w, u, 0, 25).passed;
    Eigen::VectorXd coloured = w;
    for (Eigen::Index i = 1; i < 1000; ++i) coloured(i) += 0.3 * coloured(i - 1);
    EXPECT_FALSE(residual_whiteness(coloured, 0, 25).passed);
    Eigen::VectorXd leaky = w;
    for (Eigen::Index i = 2; i < 1000; ++i) leaky(i) += 0.3 * u(i - 2);
    EXPECT_FALSE(input_independence(leaky, u, 0, 25).passed);
  }
  EXPECT_GE(white_passed, 17);  // 98 % expected for the pair of tests
}

}  // namespace
}  // namespace hil::model
