#pragma once
// Zero-order-hold discretisation through the matrix exponential:
//   exp([A B; 0 0] T) = [Phi Gamma; 0 I]
#include <optional>
#include <string>

#include <Eigen/Core>

#include "hil/model/state_space.hpp"

namespace hil::model {

struct DiscreteModel {
  Eigen::MatrixXd Phi, Gamma;
};

// Throws std::invalid_argument on mismatched sizes or T <= 0.
DiscreteModel c2d_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sample_time_s);

// The inverse: the continuous A, B whose ZOH at sample_time_s is Phi, Gamma (the principal matrix
// logarithm of [Phi Gamma; 0 I]). Undefined when Phi has an eigenvalue on the closed negative
// real axis (zero included): then nullopt and `why` says which.
struct ContinuousModel {
  Eigen::MatrixXd A, B;
};
std::optional<ContinuousModel> d2c_zoh(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Gamma,
                                       double sample_time_s, std::string& why);

}  // namespace hil::model
