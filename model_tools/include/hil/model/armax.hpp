#pragma once
// ARMAX(na, nb, nc, nk) by the prediction-error method: Levenberg-Marquardt on the sum of
// squared one-step prediction errors e(t) = (A y - B u) / C, with the exact gradient of the
// predictor (the recursion dE/dtheta(t) = g(t) - sum c_k dE/dtheta(t-k)), every step solved by
// QR on the stacked [J; sqrt(mu) D] (D: Marquardt's scaling), and C kept stable: a step that
// moves a root of C onto or outside the unit circle is refused like one that raises the loss.
//
// The start, unless given, is Hannan-Rissanen's: a high-order ARX whose residuals stand in for
// e(t), then one least-squares fit of A, B, C on them, C's unstable roots reflected inside.
#include <optional>
#include <string>

#include "hil/model/io_data.hpp"
#include "hil/model/polynomial_model.hpp"

namespace hil::model {

struct ArmaxOptions {
  int max_iterations = 100;
  double tolerance = 1e-10;              // on the relative loss decrease and the relative step
  std::optional<Eigen::VectorXd> start;  // theta to start from instead of Hannan-Rissanen
};

struct ArmaxReport {
  std::string start;  // "hannan-rissanen (arx N N nk)" or "given"
  int iterations = 0;
  bool converged = false;
  std::string stop_reason;
  double start_loss = 0.0, final_loss = 0.0;
  double gradient_norm = 0.0;  // |J^T e| / M at the end
};

struct ArmaxResult {
  PolynomialModel model;
  ArmaxReport report;
};

// Throws std::invalid_argument for bad orders (nc must be >= 1), too little data, a singular
// start regression, or a given start of the wrong size or with an unstable C.
ArmaxResult estimate_armax(const IoData& data, PolynomialOrders orders,
                           const ArmaxOptions& options = {});

}  // namespace hil::model
