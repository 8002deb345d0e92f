#pragma once
// ARX(na, nb, nk) by linear least squares on the one-step predictor: the regression
// Phi theta = y over the samples with a complete regressor, solved by a column-pivoting
// Householder QR (never the normal equations, which square the condition number), with the
// parameter covariance noise_variance * (Phi^T Phi)^-1 taken from R.
#include <string>

#include <Eigen/QR>

#include "hil/model/io_data.hpp"
#include "hil/model/polynomial_model.hpp"

namespace hil::model {

// Throws std::invalid_argument for orders out of range (nc must be 0), data too short for the
// orders, or a singular regression (rank < parameters: the input does not excite enough
// frequencies for these orders, or the model is over-parametrised).
PolynomialModel estimate_arx(const IoData& data, PolynomialOrders orders);

// The least-squares step shared with ARMAX's start: solves min |Phi theta - target| by QR and
// fills theta, covariance, loss, noise_variance and residual_count. `what` names the model in a
// rank error.
void least_squares(const Eigen::MatrixXd& Phi, const Eigen::VectorXd& target, PolynomialModel& m,
                   const std::string& what);
// noise_variance * (J^T J)^-1 from J's column-pivoting QR (J P = Q R): P R^-1 R^-T P^T.
Eigen::MatrixXd parameter_covariance(const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr,
                                     double noise_variance);

}  // namespace hil::model
