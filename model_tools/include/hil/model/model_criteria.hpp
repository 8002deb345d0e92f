#pragma once
// How good an identified model is, with the definitions MATLAB's System Identification Toolbox
// uses, so that figures compare with published ones:
//
//   loss V    = (1/M) sum e(t)^2 over the M counted one-step prediction errors
//   FPE       = V (1 + d/M) / (1 - d/M)                       (d parameters)
//   AIC       = M ln V + 2 d + M (ln 2 pi + 1)                ("raw" AIC)
//   nAIC      = ln V + 2 d / M                                (normalised AIC)
//   %FIT      = 100 (1 - |y - y_model| / |y - mean(y)|)       (NRMSE, as `compare` prints)
//
// Residual tests: the normalised autocorrelation r(k) of e for k = 1..lags and the
// cross-correlation of e(t) with u(t - k) for k = 0..lags (future inputs are left out: in closed
// loop they depend on e through the feedback). Each is judged two ways: how many lags fall
// outside the 99 % band +-2.576/sqrt(M), and a portmanteau statistic (Ljung-Box for the
// autocorrelation, M sum r^2 for the cross-correlation) against the chi-square 99 % quantile.
#include <cstddef>

#include <Eigen/Core>

namespace hil::model {

struct InformationCriteria {
  double loss = 0.0, fpe = 0.0, aic = 0.0, naic = 0.0;
};
InformationCriteria information_criteria(double sum_squared_errors, std::size_t counted,
                                         std::size_t parameters);

// %FIT of y_model against y over the samples from `first` on.
double fit_percent(const Eigen::VectorXd& y, const Eigen::VectorXd& y_model, std::size_t first);

struct CorrelationTest {
  std::size_t lags = 0;
  double band = 0.0;        // 2.576 / sqrt(M)
  double max_abs = 0.0;     // the largest |r| tested
  int max_lag = 0;          // where it is
  std::size_t outside = 0;  // lags with |r| > band
  double statistic = 0.0;   // the portmanteau statistic
  double chi2_99 = 0.0;     // its 99 % quantile under whiteness / independence
  bool passed = false;      // statistic < chi2_99
};

// e from `first` on; lags clamped to M / 4.
CorrelationTest residual_whiteness(const Eigen::VectorXd& e, std::size_t first, std::size_t lags);
CorrelationTest input_independence(const Eigen::VectorXd& e, const Eigen::VectorXd& u,
                                   std::size_t first, std::size_t lags);

// The chi-square p-quantile with k degrees of freedom (Wilson-Hilferty, < 0.5 % off for k >= 3).
double chi_square_quantile_99(std::size_t k);

}  // namespace hil::model
