#include "hil/model/arx.hpp"

#include <stdexcept>

#include <Eigen/QR>

namespace hil::model {

void least_squares(const Eigen::MatrixXd& Phi, const Eigen::VectorXd& target, PolynomialModel& m,
                   const std::string& what) {
  const Eigen::Index d = Phi.cols(), rows = Phi.rows();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Phi);
  qr.setThreshold(1e-10);
  if (qr.rank() < d) {
    throw std::invalid_argument(what + ": singular regression (rank " + std::to_string(qr.rank()) +
                                " of " + std::to_string(d) +
                                " parameters): the input does not excite these orders, or "
                                "the model has more parameters than the data supports");
  }
  m.theta = qr.solve(target);
  const double ssr = (target - Phi * m.theta).squaredNorm();
  m.residual_count = static_cast<std::size_t>(rows);
  m.loss = ssr / static_cast<double>(rows);
  m.noise_variance = ssr / static_cast<double>(rows - d);
  m.covariance = parameter_covariance(qr, m.noise_variance);
}

Eigen::MatrixXd parameter_covariance(const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr,
                                     double noise_variance) {
  const Eigen::Index d = qr.cols();
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(d, d).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd R_inv =
      R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(d, d));
  const Eigen::MatrixXd inv_perm = qr.colsPermutation() * R_inv;
  return noise_variance * inv_perm * inv_perm.transpose();
}

PolynomialModel estimate_arx(const IoData& data, PolynomialOrders orders) {
  check_orders(orders);
  if (orders.nc != 0) throw std::invalid_argument("ARX has no C polynomial: --nc must be 0");
  const std::string what = structure_name(orders);
  check_identifiable(data, orders.parameter_count(), what);
  const auto n0 = static_cast<Eigen::Index>(first_predicted_sample(orders));
  const Eigen::Index rows = data.y.size() - n0;
  const auto d = static_cast<Eigen::Index>(orders.parameter_count());
  if (rows < 2 * d + 10) {
    throw std::invalid_argument(what + ": " + std::to_string(data.y.size()) +
                                " samples leave too few complete regressors");
  }
  const Eigen::MatrixXd Phi = regression_matrix(orders, data, n0, nullptr);
  PolynomialModel m;
  m.orders = orders;
  m.sample_time_s = data.sample_time_s;
  least_squares(Phi, data.y.tail(rows), m, what);
  set_polynomials(m);
  return m;
}

}  // namespace hil::model
