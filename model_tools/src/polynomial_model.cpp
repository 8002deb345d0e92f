#include "hil/model/polynomial_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hil::model {

std::string structure_name(const PolynomialOrders& o) {
  std::vector<int> orders{o.na, o.nb};
  if (o.armax()) orders.push_back(o.nc);
  orders.push_back(o.nk);
  const bool wide = std::any_of(orders.begin(), orders.end(), [](int v) { return v > 9; });
  std::string s = o.armax() ? "armax" : "arx";
  for (std::size_t i = 0; i < orders.size(); ++i) {
    s += (wide && i > 0 ? "_" : "") + std::to_string(orders[i]);
  }
  return s;
}

void check_orders(const PolynomialOrders& o) {
  const auto check = [](int v, int lo, const char* option) {
    if (v < lo || v > 50) {
      throw std::invalid_argument(std::string(option) + " " + std::to_string(v) +
                                  ": out of range; allowed [" + std::to_string(lo) + ", 50]");
    }
  };
  check(o.na, 0, "--na");
  check(o.nb, 1, "--nb");
  check(o.nc, 0, "--nc");
  check(o.nk, 0, "--nk");
}

std::size_t first_predicted_sample(const PolynomialOrders& o) {
  return static_cast<std::size_t>(std::max(o.na, o.nk + o.nb - 1));
}

Eigen::MatrixXd regression_matrix(const PolynomialOrders& o, const IoData& data, Eigen::Index first,
                                  const Eigen::VectorXd* noise) {
  const Eigen::Index rows = data.y.size() - first;
  Eigen::MatrixXd phi(rows, static_cast<Eigen::Index>(o.parameter_count()));
  for (Eigen::Index r = 0; r < rows; ++r) {
    const Eigen::Index t = first + r;
    Eigen::Index k = 0;
    for (int i = 1; i <= o.na; ++i) phi(r, k++) = -data.y(t - i);
    for (int j = 0; j < o.nb; ++j) phi(r, k++) = data.u(t - o.nk - j);
    for (int c = 1; c <= o.nc; ++c) phi(r, k++) = (*noise)(t - c);
  }
  return phi;
}

void set_polynomials(PolynomialModel& m) {
  const auto& o = m.orders;
  if (m.theta.size() != static_cast<Eigen::Index>(o.parameter_count())) {
    throw std::logic_error("theta has the wrong size for " + structure_name(o));
  }
  m.A.assign(1, 1.0);
  m.B.assign(static_cast<std::size_t>(o.nk), 0.0);
  m.C.assign(1, 1.0);
  Eigen::Index k = 0;
  for (int i = 0; i < o.na; ++i) m.A.push_back(m.theta(k++));
  for (int i = 0; i < o.nb; ++i) m.B.push_back(m.theta(k++));
  for (int i = 0; i < o.nc; ++i) m.C.push_back(m.theta(k++));
}

std::vector<double> standard_deviations(const PolynomialModel& m, char polynomial) {
  const auto& o = m.orders;
  const auto sd = [&](Eigen::Index k) {
    return m.covariance.size() == 0 ? 0.0 : std::sqrt(std::max(0.0, m.covariance(k, k)));
  };
  std::vector<double> out;
  Eigen::Index first = 0;
  int count = o.na;
  if (polynomial == 'A') out.push_back(0.0);
  if (polynomial == 'B') {
    out.assign(static_cast<std::size_t>(o.nk), 0.0);
    first = o.na;
    count = o.nb;
  }
  if (polynomial == 'C') {
    out.push_back(0.0);
    first = o.na + o.nb;
    count = o.nc;
  }
  for (int i = 0; i < count; ++i) out.push_back(sd(first + i));
  return out;
}

Eigen::VectorXd prediction_errors(const PolynomialModel& m, const IoData& data) {
  const auto& o = m.orders;
  const Eigen::Index n = data.y.size();
  const auto n0 = static_cast<Eigen::Index>(first_predicted_sample(o));
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
  for (Eigen::Index t = n0; t < n; ++t) {
    double v = data.y(t);
    for (int i = 1; i <= o.na; ++i) v += m.A[static_cast<std::size_t>(i)] * data.y(t - i);
    for (int j = 0; j < o.nb; ++j) {
      v -= m.B[static_cast<std::size_t>(o.nk + j)] * data.u(t - o.nk - j);
    }
    for (int k = 1; k <= o.nc && t - k >= 0; ++k) v -= m.C[static_cast<std::size_t>(k)] * e(t - k);
    e(t) = v;
  }
  return e;
}

Eigen::VectorXd one_step_prediction(const PolynomialModel& m, const IoData& data) {
  return data.y - prediction_errors(m, data);
}

Eigen::VectorXd simulate(const PolynomialModel& m, const IoData& data) {
  const auto& o = m.orders;
  const Eigen::Index n = data.y.size();
  const auto n0 = static_cast<Eigen::Index>(first_predicted_sample(o));
  Eigen::VectorXd ys = data.y;
  for (Eigen::Index t = n0; t < n; ++t) {
    double v = 0.0;
    for (int i = 1; i <= o.na; ++i) v -= m.A[static_cast<std::size_t>(i)] * ys(t - i);
    for (int j = 0; j < o.nb; ++j) {
      v += m.B[static_cast<std::size_t>(o.nk + j)] * data.u(t - o.nk - j);
    }
    ys(t) = v;
  }
  return ys;
}

TransferFunction discrete_transfer_function(const PolynomialModel& m) {
  // B(z^-1)/A(z^-1) times z^n / z^n, n = max(na, len(B) - 1): descending powers of z.
  const std::size_t n = std::max(m.A.size(), m.B.size()) - 1;
  std::vector<double> num = m.B, den = m.A;
  num.resize(n + 1, 0.0);
  den.resize(n + 1, 0.0);
  while (num.size() > 1 && num.front() == 0.0) num.erase(num.begin());  // the nk delays
  TransferFunction tf;
  tf.num = num;
  tf.den = den;
  tf.zeros = polynomial_roots(num);
  tf.poles = polynomial_roots(den);
  tf.sample_time_s = m.sample_time_s;
  return minimal(tf, 1e-12);  // only the exact pairs at z = 0 of the padding
}

bool roots_inside_unit_circle(const std::vector<double>& polynomial) {
  for (const auto& r : polynomial_roots(polynomial)) {
    if (std::abs(r) >= 1.0) return false;
  }
  return true;
}

}  // namespace hil::model
