#pragma once
// Numerical Jacobians of a plant's continuous dynamics (Plant::evaluate_derivative) at an operating
// point, by central differences at steps h and h/2 combined by Richardson extrapolation (error
// O(h^4)); the difference between the two estimates is the reported error bound, and the step is
// checked: if that bound exceeds the tolerance the step is halved (down to 1e-9 relative) until it
// does not.
#include <span>

#include <Eigen/Core>

#include "hil/plant/plant.hpp"

namespace hil::model {

struct Linearization {
  Eigen::MatrixXd A;                // d f / d x
  Eigen::MatrixXd B;                // d f / d duty
  Eigen::VectorXd f0;               // f(x0, u0): zero at an equilibrium
  double max_error_estimate = 0.0;  // max |D(h) - D(h/2)| over all entries, final step
  double relative_step = 0.0;       // h / max(1, |x_j|) used
};

// Throws std::invalid_argument if the plant does not expose its dynamics or the sizes differ, and
// std::runtime_error if no step meets the tolerance (a non-smooth point: a stop, a dead zone).
Linearization linearize(const plant::Plant& plant, std::span<const double> x0,
                        std::span<const double> u0, double relative_step = 1e-4,
                        double tolerance = 1e-6);

}  // namespace hil::model
