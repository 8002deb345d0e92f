#include "hil/model/linearize.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace hil::model {
namespace {

struct Evaluator {
  const plant::Plant& plant;
  std::size_t n, m;
  Eigen::VectorXd operator()(const std::vector<double>& x, const std::vector<double>& u) const {
    std::vector<double> dx(n);
    if (!plant.evaluate_derivative(x, u, dx)) {
      throw std::invalid_argument("linearize: plant \"" + std::string(plant.name()) +
                                  "\" rejected the state/input sizes");
    }
    return Eigen::Map<const Eigen::VectorXd>(dx.data(), static_cast<Eigen::Index>(n));
  }
};

// Central-difference column at step h for variable j of v (x or u).
Eigen::VectorXd column(const Evaluator& f, std::vector<double> x, std::vector<double> u,
                       bool of_input, std::size_t j, double h) {
  auto& v = of_input ? u : x;
  const double centre = v[j];
  v[j] = centre + h;
  const Eigen::VectorXd plus = f(x, u);
  v[j] = centre - h;
  const Eigen::VectorXd minus = f(x, u);
  return (plus - minus) / (2.0 * h);
}

}  // namespace

Linearization linearize(const plant::Plant& plant, std::span<const double> x0,
                        std::span<const double> u0, double relative_step, double tolerance) {
  const std::size_t n = plant.state().size();
  const std::size_t m = plant.input_count();
  if (m == 0) {
    throw std::invalid_argument("linearize: plant \"" + std::string(plant.name()) +
                                "\" does not expose its dynamics");
  }
  if (x0.size() != n || u0.size() != m) {
    throw std::invalid_argument("linearize: operating point has " + std::to_string(x0.size()) +
                                " states and " + std::to_string(u0.size()) +
                                " inputs; allowed exactly " + std::to_string(n) + " and " +
                                std::to_string(m));
  }
  const Evaluator f{plant, n, m};
  const std::vector<double> x(x0.begin(), x0.end()), u(u0.begin(), u0.end());
  Linearization lin;
  lin.f0 = f(x, u);
  double scale = 1.0;  // errors are judged against the largest Jacobian entry
  for (double rel = relative_step; rel >= 1e-9; rel *= 0.5) {
    lin.A = Eigen::MatrixXd(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    lin.B = Eigen::MatrixXd(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(m));
    double error = 0.0;
    for (std::size_t j = 0; j < n + m; ++j) {
      const bool of_input = j >= n;
      const std::size_t k = of_input ? j - n : j;
      const double h = rel * std::max(1.0, std::abs(of_input ? u[k] : x[k]));
      const Eigen::VectorXd coarse = column(f, x, u, of_input, k, h);
      const Eigen::VectorXd fine = column(f, x, u, of_input, k, 0.5 * h);
      const Eigen::VectorXd best = (4.0 * fine - coarse) / 3.0;
      error = std::max(error, (fine - coarse).cwiseAbs().maxCoeff());
      if (of_input) {
        lin.B.col(static_cast<Eigen::Index>(k)) = best;
      } else {
        lin.A.col(static_cast<Eigen::Index>(k)) = best;
      }
    }
    scale = std::max({1.0, lin.A.cwiseAbs().maxCoeff(), lin.B.cwiseAbs().maxCoeff()});
    lin.max_error_estimate = error;
    lin.relative_step = rel;
    if (error <= tolerance * scale) return lin;
  }
  throw std::runtime_error("linearize: no difference step met the tolerance " +
                           std::to_string(tolerance) + " (error estimate " +
                           std::to_string(lin.max_error_estimate) +
                           "): the dynamics are not smooth at this operating point");
}

}  // namespace hil::model
