#include "hil/model/c2d.hpp"

#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace hil::model {

DiscreteModel c2d_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sample_time_s) {
  if (A.rows() != A.cols() || B.rows() != A.rows()) {
    throw std::invalid_argument("c2d: A must be square and B have as many rows as A; got A " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + ", B " +
                                std::to_string(B.rows()) + "x" + std::to_string(B.cols()));
  }
  if (!(sample_time_s > 0.0) || !std::isfinite(sample_time_s)) {
    throw std::invalid_argument("c2d: sample time = " + std::to_string(sample_time_s) +
                                ": allowed > 0");
  }
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = A * sample_time_s;
  augmented.topRightCorner(n, m) = B * sample_time_s;
  const Eigen::MatrixXd e = augmented.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

}  // namespace hil::model
