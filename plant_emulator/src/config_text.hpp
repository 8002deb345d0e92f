#pragma once
// Text helpers for configuration error messages (private to hil_plant).
#include <string>

namespace hil::plant::config_text {

// Shortest readable form: 10000, 0.0012, 1e6, -3.
std::string format_number(double value);

// A numeric interval with open or closed ends; contains() rejects NaN.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;

  static constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr Range left_open(double lo, double hi) { return {lo, hi, true, false}; }

  bool contains(double v) const noexcept {
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
  }
  std::string text() const;  // "(0, 10000]"
};

}  // namespace hil::plant::config_text
