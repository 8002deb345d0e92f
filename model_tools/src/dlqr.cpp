#include "hil/model/dlqr.hpp"

#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace hil::model {

LqrResult dlqr(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Gamma, const Eigen::MatrixXd& Q,
               const Eigen::MatrixXd& R) {
  const Eigen::Index n = Phi.rows(), m = Gamma.cols();
  if (Phi.cols() != n || Gamma.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != m ||
      R.cols() != m) {
    throw std::invalid_argument("lqr: sizes do not match: Phi " + std::to_string(n) + "x" +
                                std::to_string(Phi.cols()) + ", Gamma " +
                                std::to_string(Gamma.rows()) + "x" + std::to_string(m) + ", Q " +
                                std::to_string(Q.rows()) + "x" + std::to_string(Q.cols()) + ", R " +
                                std::to_string(R.rows()) + "x" + std::to_string(R.cols()) +
                                "; allowed Q n x n and R m x m");
  }
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  // SDA: A_k -> 0, G_k -> controllability Gramian-like, H_k -> P.
  Eigen::MatrixXd Ak = Phi;
  Eigen::MatrixXd Gk = Gamma * R.ldlt().solve(Gamma.transpose());
  Eigen::MatrixXd Hk = Q;
  LqrResult result;
  for (int k = 0; k < 100; ++k) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + Gk * Hk);
    const Eigen::MatrixXd WA = W.solve(Ak);
    const Eigen::MatrixXd WG = W.solve(Gk);
    const Eigen::MatrixXd H_next = Hk + Ak.transpose() * Hk * WA;
    const Eigen::MatrixXd G_next = Gk + Ak * WG * Ak.transpose();
    const Eigen::MatrixXd A_next = Ak * WA;
    const double change = (H_next - Hk).cwiseAbs().maxCoeff();
    Ak = A_next;
    Gk = G_next;
    Hk = H_next;
    result.iterations = k + 1;
    if (change <= 1e-14 * std::max(1.0, Hk.cwiseAbs().maxCoeff())) break;
  }
  const Eigen::MatrixXd P = 0.5 * (Hk + Hk.transpose());
  const Eigen::MatrixXd S = R + Gamma.transpose() * P * Gamma;
  const Eigen::MatrixXd K = S.ldlt().solve(Gamma.transpose() * P * Phi);
  const Eigen::MatrixXd dare = Phi.transpose() * P * Phi - Phi.transpose() * P * Gamma * K + Q;
  result.riccati_residual =
      (dare - P).cwiseAbs().maxCoeff() / std::max(1.0, P.cwiseAbs().maxCoeff());
  if (!P.allFinite() || result.riccati_residual > 1e-9) {
    throw std::runtime_error("lqr: the Riccati iteration did not converge (residual " +
                             std::to_string(result.riccati_residual) +
                             "); (Phi, Gamma) must be stabilisable and (Phi, Q) detectable");
  }
  result.K = K;
  result.P = P;
  result.closed_loop_poles = Eigen::EigenSolver<Eigen::MatrixXd>(Phi - Gamma * K).eigenvalues();
  return result;
}

}  // namespace hil::model
