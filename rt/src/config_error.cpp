#include "hil/rt/config_error.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace hil::rt {

std::string format_config_diagnostic(const ConfigDiagnostic& d) {
  std::string out = d.file + ": ";
  if (!d.key.empty()) out += d.key + (d.value.empty() ? "" : " = " + d.value) + ": ";
  out += d.problem;
  if (!d.allowed.empty()) out += "; allowed " + d.allowed;
  return out;
}

namespace config {
namespace {

// printf writes exponents as e+06 / e-05; shorten to e6 / e-5.
std::string tidy_exponent(const std::string& text) {
  const auto e = text.find('e');
  if (e == std::string::npos) return text;
  std::string exponent = text.substr(e + 1);
  std::string sign;
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
    if (exponent[0] == '-') sign = "-";
    exponent.erase(0, 1);
  }
  while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
  return text.substr(0, e) + "e" + sign + exponent;
}

}  // namespace

std::string format_number(double value) {
  char buffer[40];
  if (!std::isfinite(value)) {
    std::snprintf(buffer, sizeof buffer, "%g", value);
    return buffer;
  }
  // Small whole numbers read best without an exponent (100, 10000).
  if (value == std::trunc(value) && std::abs(value) < 1e5) {
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
    return buffer;
  }
  // Otherwise the shortest text that reads back as the same double (0.0012, 1e6, 16777216).
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return tidy_exponent(buffer);
}

std::string Range::text() const {
  return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

}  // namespace config
}  // namespace hil::rt
