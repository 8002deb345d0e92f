#pragma once
// Discrete SISO polynomial models in MATLAB's convention (System Identification Toolbox):
//
//   A(q) y(t) = B(q) u(t) + C(q) e(t),   q^-1 the one-sample delay,
//   A = [1 a1 .. a_na],  B = [0 .. 0 (nk zeros) b1 .. b_nb],  C = [1 c1 .. c_nc]
//
// ARX has C = 1. The parameter vector is theta = [a1 .. a_na, b1 .. b_nb, c1 .. c_nc], and the
// one-step prediction error is e(t) = y(t) - phi(t) theta with the regressor
//   phi(t) = [-y(t-1) .. -y(t-na), u(t-nk) .. u(t-nk-nb+1), e(t-1) .. e(t-nc)].
// Samples before first_predicted_sample() have no complete regressor: their errors are taken as
// zero and not counted.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hil/model/io_data.hpp"
#include "hil/model/transfer_function.hpp"

namespace hil::model {

struct PolynomialOrders {
  int na = 2, nb = 2, nc = 0, nk = 1;
  bool armax() const noexcept { return nc > 0; }
  std::size_t parameter_count() const noexcept { return static_cast<std::size_t>(na + nb + nc); }
};

// "arx221", "armax2211" (orders > 9 are separated by '_': "arx12_2_1").
std::string structure_name(const PolynomialOrders& o);
// Throws std::invalid_argument unless na, nc, nk >= 0, nb >= 1 and every order <= 50.
void check_orders(const PolynomialOrders& o);
// max(na, nk + nb - 1): the first sample whose regressor is complete.
std::size_t first_predicted_sample(const PolynomialOrders& o);

struct PolynomialModel {
  PolynomialOrders orders;
  std::vector<double> A, B, C;  // the convention above
  Eigen::VectorXd theta;
  Eigen::MatrixXd covariance;      // of theta: noise_variance * (J^T J)^-1
  double noise_variance = 0.0;     // SSR / (M - d)
  double loss = 0.0;               // V = SSR / M on the estimation data
  std::size_t residual_count = 0;  // M
  double sample_time_s = 0.0;
};

// The rows phi(t) for t = first .. N-1 (the regressor above), with `noise` standing in for e in
// the C columns (nullptr when nc = 0).
Eigen::MatrixXd regression_matrix(const PolynomialOrders& o, const IoData& data, Eigen::Index first,
                                  const Eigen::VectorXd* noise);

// A, B, C from theta (and theta's size checked against the orders).
void set_polynomials(PolynomialModel& m);
// Standard deviations of A, B, C's entries (0 for the fixed leading 1 and the nk zeros).
std::vector<double> standard_deviations(const PolynomialModel& m, char polynomial);

// e(t) for every sample (zero before first_predicted_sample()).
Eigen::VectorXd prediction_errors(const PolynomialModel& m, const IoData& data);
// The one-step-ahead prediction y(t) - e(t); the measured y before first_predicted_sample().
Eigen::VectorXd one_step_prediction(const PolynomialModel& m, const IoData& data);
// Simulation of B/A u from the input alone, started from the measured y of the first
// first_predicted_sample() samples.
Eigen::VectorXd simulate(const PolynomialModel& m, const IoData& data);

// B(z)/A(z) in descending powers of z (common pole-zero pairs at z = 0 cancelled).
TransferFunction discrete_transfer_function(const PolynomialModel& m);
// All roots of a polynomial (descending powers of z: A or C) strictly inside the unit circle.
bool roots_inside_unit_circle(const std::vector<double>& polynomial);

}  // namespace hil::model
