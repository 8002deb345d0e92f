#pragma once
// SISO transfer functions from state space, num(x)/den(x) with x = s (continuous) or z (discrete),
// coefficients in descending powers, den monic.
//
//   den(x) = det(xI - A),   num(x) = det(xI - A + B C) - det(xI - A) + D den(x)
// (the first two are equal up to C adj(xI - A) B, by the matrix determinant lemma). The minimal
// form cancels pole-zero pairs that agree to a relative tolerance.
#include <complex>
#include <vector>

#include <Eigen/Core>

#include "hil/model/state_space.hpp"

namespace hil::model {

struct TransferFunction {
  std::vector<double> num;  // descending powers
  std::vector<double> den;  // descending powers, den[0] == 1
  std::vector<std::complex<double>> zeros, poles;
  double sample_time_s = 0.0;  // 0 = continuous (s), else z
  int cancelled_pairs = 0;
};

// Characteristic polynomial det(xI - M), descending, monic.
std::vector<double> characteristic_polynomial(const Eigen::MatrixXd& M);
// Roots of a polynomial (descending coefficients; leading zeros are ignored).
std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& coefficients);
// Monic polynomial with these roots (conjugate pairs give real coefficients), times gain.
std::vector<double> polynomial_from_roots(const std::vector<std::complex<double>>& roots,
                                          double gain);

// Throws std::invalid_argument unless B is n x 1, C 1 x n, D 1 x 1.
TransferFunction ss_to_tf(const StateSpace& sys);
// Cancels pole-zero pairs with |p - z| <= tolerance * max(1, |p|).
TransferFunction minimal(const TransferFunction& tf, double tolerance = 1e-7);
// Controllable canonical realisation of num/den (descending, deg num <= deg den).
StateSpace tf_to_ss(const std::vector<double>& num, const std::vector<double>& den);

}  // namespace hil::model
