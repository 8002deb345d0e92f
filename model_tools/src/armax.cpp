#include "hil/model/armax.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <Eigen/QR>

#include "hil/model/arx.hpp"

namespace hil::model {
namespace {

// Hannan-Rissanen: residuals of ARX(nh, nh, nk) as the noise, then A, B, C by least squares.
Eigen::VectorXd hannan_rissanen(const IoData& data, const PolynomialOrders& o, std::string& start) {
  const auto n = static_cast<int>(data.y.size());
  const int nh = std::clamp(3 * (o.na + o.nc) + o.nb, 8, std::max(2, (n - 10) / 6));
  const PolynomialOrders high{nh, nh, 0, o.nk};
  const PolynomialModel arx = estimate_arx(data, high);
  const Eigen::VectorXd noise = prediction_errors(arx, data);
  start = "hannan-rissanen (arx " + std::to_string(nh) + " " + std::to_string(nh) + " " +
          std::to_string(o.nk) + ")";
  const auto n0 = static_cast<Eigen::Index>(first_predicted_sample(high)) + o.nc;
  const Eigen::Index rows = data.y.size() - n0;
  const Eigen::MatrixXd Phi = regression_matrix(o, data, n0, &noise);
  PolynomialModel m;
  m.orders = o;
  least_squares(Phi, data.y.tail(rows), m, structure_name(o) + " start");
  return m.theta;
}

// C's roots outside the unit circle reflected inside (1/conj(r)), which keeps the spectrum.
void stabilise_c(Eigen::VectorXd& theta, const PolynomialOrders& o) {
  std::vector<double> C{1.0};
  for (int k = 0; k < o.nc; ++k) C.push_back(theta(o.na + o.nb + k));
  auto roots = polynomial_roots(C);
  bool changed = false;
  for (auto& r : roots) {
    if (std::abs(r) >= 1.0) {
      r = 1.0 / std::conj(r);
      changed = true;
    }
    if (std::abs(r) > 0.99) {  // on the circle: pulled just inside
      r *= 0.99 / std::abs(r);
      changed = true;
    }
  }
  if (!changed) return;
  const auto stable = polynomial_from_roots(roots, 1.0);
  for (int k = 0; k < o.nc; ++k) theta(o.na + o.nb + k) = stable[static_cast<std::size_t>(k + 1)];
}

struct Linearisation {
  Eigen::VectorXd e;  // prediction errors of the counted samples
  Eigen::MatrixXd J;  // de/dtheta, one row per counted sample
};

Linearisation linearise(const PolynomialModel& m, const IoData& data) {
  const auto& o = m.orders;
  const auto n0 = static_cast<Eigen::Index>(first_predicted_sample(o));
  const Eigen::Index rows = data.y.size() - n0;
  const Eigen::VectorXd e_all = prediction_errors(m, data);
  // de/dtheta(t) = -phi(t) - sum c_k de/dtheta(t - k): the regressor filtered by 1/C.
  Linearisation l{e_all.tail(rows), -regression_matrix(o, data, n0, &e_all)};
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (int c = 1; c <= o.nc && r - c >= 0; ++c) {
      l.J.row(r) -= m.C[static_cast<std::size_t>(c)] * l.J.row(r - c);
    }
  }
  return l;
}

PolynomialModel with_theta(const PolynomialModel& base, const Eigen::VectorXd& theta) {
  PolynomialModel m = base;
  m.theta = theta;
  set_polynomials(m);
  return m;
}

double loss_of(const PolynomialModel& m, const IoData& data) {
  const auto n0 = static_cast<Eigen::Index>(first_predicted_sample(m.orders));
  const Eigen::Index rows = data.y.size() - n0;
  return prediction_errors(m, data).tail(rows).squaredNorm() / static_cast<double>(rows);
}

// The Levenberg-Marquardt step for damping mu: min |J delta + e|^2 + mu |D delta|^2.
Eigen::VectorXd lm_step(const Linearisation& l, double mu) {
  const Eigen::Index rows = l.J.rows(), d = l.J.cols();
  Eigen::MatrixXd stacked(rows + d, d);
  stacked.topRows(rows) = l.J;
  const Eigen::VectorXd scale = l.J.colwise().norm().transpose().cwiseMax(1e-12);
  stacked.bottomRows(d) = (std::sqrt(mu) * scale).asDiagonal();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(rows + d);
  rhs.head(rows) = -l.e;
  return stacked.colPivHouseholderQr().solve(rhs);
}

void fill_statistics(PolynomialModel& m, const IoData& data) {
  const Linearisation l = linearise(m, data);
  const auto rows = static_cast<double>(l.J.rows());
  const auto d = static_cast<double>(l.J.cols());
  m.residual_count = static_cast<std::size_t>(l.J.rows());
  m.loss = l.e.squaredNorm() / rows;
  m.noise_variance = l.e.squaredNorm() / (rows - d);
  m.covariance = parameter_covariance(l.J.colPivHouseholderQr(), m.noise_variance);
}

}  // namespace

ArmaxResult estimate_armax(const IoData& data, PolynomialOrders orders,
                           const ArmaxOptions& options) {
  check_orders(orders);
  if (orders.nc < 1) throw std::invalid_argument("ARMAX needs --nc >= 1 (nc = 0 is ARX)");
  const std::string what = structure_name(orders);
  check_identifiable(data, orders.parameter_count(), what);
  ArmaxResult out;
  out.model.orders = orders;
  out.model.sample_time_s = data.sample_time_s;
  Eigen::VectorXd theta;
  if (options.start) {
    theta = *options.start;
    out.report.start = "given";
    if (theta.size() != static_cast<Eigen::Index>(orders.parameter_count())) {
      throw std::invalid_argument(what + ": the start has " + std::to_string(theta.size()) +
                                  " parameters; allowed exactly " +
                                  std::to_string(orders.parameter_count()));
    }
  } else {
    theta = hannan_rissanen(data, orders, out.report.start);
  }
  stabilise_c(theta, orders);
  PolynomialModel m = with_theta(out.model, theta);
  double loss = loss_of(m, data);
  out.report.start_loss = loss;
  double mu = 1e-4;
  out.report.stop_reason = "iteration limit";
  for (int it = 1; it <= options.max_iterations; ++it) {
    out.report.iterations = it;
    const Linearisation l = linearise(m, data);
    bool accepted = false;
    Eigen::VectorXd step;
    double new_loss = loss;
    PolynomialModel next = m;
    while (!accepted && mu <= 1e12) {
      step = lm_step(l, mu);
      next = with_theta(m, m.theta + step);
      if (roots_inside_unit_circle(next.C)) {
        new_loss = loss_of(next, data);
        accepted = new_loss < loss;
      }
      if (!accepted) mu *= 10.0;
    }
    if (!accepted) {
      out.report.converged = true;
      out.report.stop_reason = "at a minimum: no step lowers the loss";
      break;
    }
    const double decrease = (loss - new_loss) / loss;
    const double step_size = step.norm() / (m.theta.norm() + 1e-12);
    m = next;
    loss = new_loss;
    mu = std::max(mu / 10.0, 1e-12);
    if (decrease < options.tolerance || step_size < options.tolerance) {
      out.report.converged = true;
      out.report.stop_reason = decrease < options.tolerance
                                   ? "relative loss decrease below tolerance"
                                   : "relative step below tolerance";
      break;
    }
  }
  fill_statistics(m, data);
  const Linearisation l = linearise(m, data);
  out.report.final_loss = m.loss;
  out.report.gradient_norm = (l.J.transpose() * l.e).norm() / static_cast<double>(l.J.rows());
  out.model = m;
  return out;
}

}  // namespace hil::model
