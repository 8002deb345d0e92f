#pragma once
// Linear time-invariant systems and the matrix text format of the hil-model command line.
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace hil::model {

// dx/dt = A x + B u, y = C x + D u (continuous), or x[k+1] = A x[k] + B u[k] (discrete, then
// sample_time_s > 0).
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  double sample_time_s = 0.0;  // 0 = continuous
};

// "0,1,0;41.5995,-0.0792,7.1793;0,0,-66.8094": rows separated by ';', entries by ',' (spaces
// allowed). Throws std::invalid_argument naming what (e.g. "--A") and the offending text.
Eigen::MatrixXd parse_matrix(std::string_view text, std::string_view what);
// "100,1,1" -> a column vector.
Eigen::VectorXd parse_vector(std::string_view text, std::string_view what);

}  // namespace hil::model
