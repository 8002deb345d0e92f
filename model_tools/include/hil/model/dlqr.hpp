#pragma once
// Discrete LQR: minimises sum x'Qx + u'Ru for x[k+1] = Phi x + Gamma u with u = -K x, P from the
// discrete algebraic Riccati equation
//   P = Phi' P Phi - Phi' P Gamma (R + Gamma' P Gamma)^-1 Gamma' P Phi + Q,
// solved by the structure-preserving doubling algorithm (quadratic convergence) and checked by its
// residual.
#include <Eigen/Core>

namespace hil::model {

struct LqrResult {
  Eigen::MatrixXd K;  // u = -K x
  Eigen::MatrixXd P;
  Eigen::VectorXcd closed_loop_poles;  // eigenvalues of Phi - Gamma K
  double riccati_residual = 0.0;       // max |DARE(P) - P| / max(1, max |P|)
  int iterations = 0;
};

// Throws std::invalid_argument on wrong sizes, std::runtime_error if the iteration does not
// converge (not stabilisable / detectable) or the residual exceeds 1e-9.
LqrResult dlqr(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Gamma, const Eigen::MatrixXd& Q,
               const Eigen::MatrixXd& R);

}  // namespace hil::model
