#include "hil/model/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace hil::model {
namespace {

std::vector<double> trimmed(const std::vector<double>& c) {
  double scale = 0.0;
  for (const double v : c) scale = std::max(scale, std::abs(v));
  std::size_t first = 0;
  // Leading coefficients at rounding-noise level are zeros of the exact polynomial.
  while (first + 1 < c.size() && std::abs(c[first]) <= 1e-11 * scale) ++first;
  return {c.begin() + static_cast<std::ptrdiff_t>(first), c.end()};
}

std::vector<double> subtract(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out(std::max(a.size(), b.size()), 0.0);
  const std::size_t oa = out.size() - a.size(), ob = out.size() - b.size();
  for (std::size_t i = 0; i < a.size(); ++i) out[oa + i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) out[ob + i] -= b[i];
  return out;
}

}  // namespace

std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& coefficients) {
  const auto c = trimmed(coefficients);
  const std::size_t degree = c.size() - 1;
  if (degree == 0 || c[0] == 0.0) return {};
  Eigen::MatrixXd companion =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(degree), static_cast<Eigen::Index>(degree));
  for (std::size_t j = 0; j < degree; ++j)
    companion(0, static_cast<Eigen::Index>(j)) = -c[j + 1] / c[0];
  for (std::size_t i = 1; i < degree; ++i) {
    companion(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i - 1)) = 1.0;
  }
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(companion).eigenvalues();
  return {ev.data(), ev.data() + ev.size()};
}

std::vector<double> polynomial_from_roots(const std::vector<std::complex<double>>& roots,
                                          double gain) {
  std::vector<std::complex<double>> p{1.0};
  for (const auto& r : roots) {
    std::vector<std::complex<double>> next(p.size() + 1, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      next[i] += p[i];
      next[i + 1] -= r * p[i];
    }
    p = std::move(next);
  }
  std::vector<double> out;
  for (const auto& v : p) out.push_back(gain * v.real());
  return out;
}

std::vector<double> characteristic_polynomial(const Eigen::MatrixXd& M) {
  if (M.rows() == 0) return {1.0};
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(M).eigenvalues();
  return polynomial_from_roots({ev.data(), ev.data() + ev.size()}, 1.0);
}

TransferFunction ss_to_tf(const StateSpace& sys) {
  const Eigen::Index n = sys.A.rows();
  if (sys.A.cols() != n || sys.B.rows() != n || sys.B.cols() != 1 || sys.C.rows() != 1 ||
      sys.C.cols() != n || sys.D.rows() != 1 || sys.D.cols() != 1) {
    throw std::invalid_argument(
        "tf: a SISO system is needed: A n x n, B n x 1, C 1 x n, D 1 x 1; got A " +
        std::to_string(sys.A.rows()) + "x" + std::to_string(sys.A.cols()) + ", B " +
        std::to_string(sys.B.rows()) + "x" + std::to_string(sys.B.cols()) + ", C " +
        std::to_string(sys.C.rows()) + "x" + std::to_string(sys.C.cols()));
  }
  TransferFunction tf;
  tf.sample_time_s = sys.sample_time_s;
  tf.den = characteristic_polynomial(sys.A);
  const auto shifted = characteristic_polynomial(sys.A - sys.B * sys.C);
  auto num = subtract(shifted, tf.den);
  const double d = sys.D(0, 0);
  for (std::size_t i = 0; i < tf.den.size(); ++i)
    num[num.size() - tf.den.size() + i] += d * tf.den[i];
  tf.num = trimmed(num);
  tf.poles = polynomial_roots(tf.den);
  tf.zeros = polynomial_roots(tf.num);
  return tf;
}

TransferFunction minimal(const TransferFunction& tf, double tolerance) {
  TransferFunction out = tf;
  std::vector<std::complex<double>> zeros = tf.zeros, poles = tf.poles;
  std::vector<bool> zero_used(zeros.size(), false);
  std::vector<std::complex<double>> kept_poles;
  for (const auto& p : poles) {
    bool cancelled = false;
    for (std::size_t i = 0; i < zeros.size(); ++i) {
      if (!zero_used[i] && std::abs(zeros[i] - p) <= tolerance * std::max(1.0, std::abs(p))) {
        zero_used[i] = true;
        cancelled = true;
        ++out.cancelled_pairs;
        break;
      }
    }
    if (!cancelled) kept_poles.push_back(p);
  }
  std::vector<std::complex<double>> kept_zeros;
  for (std::size_t i = 0; i < zeros.size(); ++i) {
    if (!zero_used[i]) kept_zeros.push_back(zeros[i]);
  }
  const double gain = tf.num.empty() ? 0.0 : tf.num.front();
  out.zeros = kept_zeros;
  out.poles = kept_poles;
  // Exact zeros/poles at the origin stay exactly zero in the coefficients.
  auto clean = [](std::vector<std::complex<double>>& roots) {
    for (auto& r : roots) {
      if (std::abs(r) < 1e-12) r = 0.0;
    }
  };
  clean(out.zeros);
  clean(out.poles);
  out.num = polynomial_from_roots(out.zeros, gain);
  out.den = polynomial_from_roots(out.poles, 1.0);
  return out;
}

StateSpace tf_to_ss(const std::vector<double>& num_in, const std::vector<double>& den_in) {
  const auto den = trimmed(den_in);
  auto num = trimmed(num_in);
  if (den.empty() || den[0] == 0.0 || num.size() > den.size()) {
    throw std::invalid_argument(
        "tf_to_ss: need a proper transfer function (deg num <= deg den, den != 0)");
  }
  const std::size_t n = den.size() - 1;
  const double lead = den[0];
  std::vector<double> a(den.size()), b(den.size(), 0.0);
  for (std::size_t i = 0; i < den.size(); ++i) a[i] = den[i] / lead;
  for (std::size_t i = 0; i < num.size(); ++i) b[den.size() - num.size() + i] = num[i] / lead;
  StateSpace sys;
  const auto N = static_cast<Eigen::Index>(n);
  sys.A = Eigen::MatrixXd::Zero(N, N);
  sys.B = Eigen::MatrixXd::Zero(N, 1);
  sys.C = Eigen::MatrixXd::Zero(1, N);
  sys.D = Eigen::MatrixXd::Constant(1, 1, b[0]);
  // Controllable canonical form: x1' = x2, ..., xn' = -a_n x1 - ... - a_1 xn + u.
  for (Eigen::Index i = 0; i + 1 < N; ++i) sys.A(i, i + 1) = 1.0;
  for (std::size_t j = 0; j < n; ++j) {
    sys.A(N - 1, static_cast<Eigen::Index>(j)) = -a[n - j];
    sys.C(0, static_cast<Eigen::Index>(j)) = b[n - j] - a[n - j] * b[0];
  }
  if (N > 0) sys.B(N - 1, 0) = 1.0;
  return sys;
}

}  // namespace hil::model
