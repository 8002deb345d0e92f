#pragma once
// Ordinary least-squares straight line y = intercept + slope * x (for RSS and fd trends).
#include <cstddef>
#include <vector>

namespace hil::soak {

struct LinearFit {
  std::size_t points = 0;
  double slope = 0;  // y units per x unit
  double intercept = 0;
  double r_squared = 0;  // 0 when y is constant or there are fewer than 3 points
};

// Needs x and y of the same length; fewer than 2 points (or all x equal) gives slope 0.
LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace hil::soak
