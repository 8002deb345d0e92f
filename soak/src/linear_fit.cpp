#include "hil/soak/linear_fit.hpp"

#include <stdexcept>

namespace hil::soak {

LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("fit_line: x and y differ in length");
  LinearFit f;
  f.points = x.size();
  if (x.empty()) return f;
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  // Centred sums: no cancellation when x is large (e.g. seconds since the epoch).
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  f.intercept = my;
  if (x.size() < 2 || sxx == 0) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  if (x.size() >= 3 && syy > 0) f.r_squared = (sxy * sxy) / (sxx * syy);
  return f;
}

}  // namespace hil::soak
