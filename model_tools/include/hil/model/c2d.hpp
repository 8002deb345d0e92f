#pragma once
// Zero-order-hold discretisation through the matrix exponential:
//   exp([A B; 0 0] T) = [Phi Gamma; 0 I]
#include <Eigen/Core>

#include "hil/model/state_space.hpp"

namespace hil::model {

struct DiscreteModel {
  Eigen::MatrixXd Phi, Gamma;
};

// Throws std::invalid_argument on mismatched sizes or T <= 0.
DiscreteModel c2d_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sample_time_s);

}  // namespace hil::model
