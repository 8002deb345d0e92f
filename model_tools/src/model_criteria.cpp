#include "hil/model/model_criteria.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hil::model {
namespace {

constexpr double kZ99 = 2.5758293035489;     // two-sided 99 % normal quantile
constexpr double kZ99One = 2.3263478740408;  // one-sided 99 % normal quantile

Eigen::VectorXd counted(const Eigen::VectorXd& v, std::size_t first) {
  const auto f = std::min(static_cast<Eigen::Index>(first), v.size());
  return v.tail(v.size() - f);
}

}  // namespace

InformationCriteria information_criteria(double sum_squared_errors, std::size_t counted_samples,
                                         std::size_t parameters) {
  const auto m = static_cast<double>(counted_samples);
  const auto d = static_cast<double>(parameters);
  InformationCriteria c;
  c.loss = sum_squared_errors / m;
  c.fpe = c.loss * (1.0 + d / m) / (1.0 - d / m);
  c.naic = std::log(c.loss) + 2.0 * d / m;
  c.aic = m * std::log(c.loss) + 2.0 * d + m * (std::log(2.0 * std::numbers::pi) + 1.0);
  return c;
}

double fit_percent(const Eigen::VectorXd& y, const Eigen::VectorXd& y_model, std::size_t first) {
  const Eigen::VectorXd a = counted(y, first), b = counted(y_model, first);
  const double spread = (a.array() - a.mean()).matrix().norm();
  return 100.0 * (1.0 - (a - b).norm() / spread);
}

double chi_square_quantile_99(std::size_t k) {
  const auto kd = static_cast<double>(k);
  const double h = 2.0 / (9.0 * kd);
  return kd * std::pow(1.0 - h + kZ99One * std::sqrt(h), 3.0);
}

CorrelationTest residual_whiteness(const Eigen::VectorXd& e_all, std::size_t first,
                                   std::size_t lags) {
  const Eigen::VectorXd e = counted(e_all, first);
  const auto m = static_cast<std::size_t>(e.size());
  CorrelationTest t;
  t.lags = std::max<std::size_t>(1, std::min(lags, m / 4));
  t.band = kZ99 / std::sqrt(static_cast<double>(m));
  const double r0 = e.squaredNorm();
  for (std::size_t k = 1; k <= t.lags; ++k) {
    const auto n = static_cast<Eigen::Index>(m - k);
    const double r = e.tail(n).dot(e.head(n)) / r0;
    if (std::abs(r) > t.max_abs) {
      t.max_abs = std::abs(r);
      t.max_lag = static_cast<int>(k);
    }
    t.outside += std::abs(r) > t.band ? 1 : 0;
    t.statistic += r * r / static_cast<double>(m - k);
  }
  t.statistic *= static_cast<double>(m) * static_cast<double>(m + 2);
  t.chi2_99 = chi_square_quantile_99(t.lags);
  t.passed = t.statistic < t.chi2_99;
  return t;
}

CorrelationTest input_independence(const Eigen::VectorXd& e_all, const Eigen::VectorXd& u_all,
                                   std::size_t first, std::size_t lags) {
  const Eigen::VectorXd e = counted(e_all, first);
  const Eigen::VectorXd u = (u_all.array() - u_all.mean()).matrix();
  const auto m = static_cast<std::size_t>(e.size());
  const auto offset = static_cast<Eigen::Index>(u.size()) - static_cast<Eigen::Index>(m);
  CorrelationTest t;
  t.lags = std::min(lags, m / 4);
  t.band = kZ99 / std::sqrt(static_cast<double>(m));
  const double norm = std::sqrt(e.squaredNorm() * counted(u, first).squaredNorm());
  for (std::size_t k = 0; k <= t.lags; ++k) {
    // e(t) against u(t - k) for the counted t with t - k inside the data.
    const auto ki = static_cast<Eigen::Index>(k);
    const Eigen::Index skip = std::max<Eigen::Index>(0, ki - offset);
    const Eigen::Index n = e.size() - skip;
    const double r = e.tail(n).dot(u.segment(offset + skip - ki, n)) / norm;
    if (std::abs(r) > t.max_abs) {
      t.max_abs = std::abs(r);
      t.max_lag = static_cast<int>(k);
    }
    t.outside += std::abs(r) > t.band ? 1 : 0;
    t.statistic += r * r;
  }
  t.statistic *= static_cast<double>(m);
  t.chi2_99 = chi_square_quantile_99(t.lags + 1);
  t.passed = t.statistic < t.chi2_99;
  return t;
}

}  // namespace hil::model
