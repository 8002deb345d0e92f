#include "hil/model/c2d.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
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

std::optional<ContinuousModel> d2c_zoh(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Gamma,
                                       double sample_time_s, std::string& why) {
  const Eigen::Index n = Phi.rows(), m = Gamma.cols();
  const Eigen::VectorXcd eig = Phi.eigenvalues();
  for (const auto& p : eig) {
    if (p.real() <= 0.0 && std::abs(p.imag()) <= 1e-9 * std::max(1.0, std::abs(p))) {
      why = "a pole at z = " + std::to_string(p.real()) +
            " (on the negative real axis or at 0) has no continuous equivalent";
      return std::nullopt;
    }
  }
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Identity(n + m, n + m);
  augmented.topLeftCorner(n, n) = Phi;
  augmented.topRightCorner(n, m) = Gamma;
  const Eigen::MatrixXd l = augmented.log() / sample_time_s;
  return ContinuousModel{l.topLeftCorner(n, n), l.topRightCorner(n, m)};
}

}  // namespace hil::model
