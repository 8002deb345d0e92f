#pragma once
// Angles from upright for judging and display: a pendulum that fell and came round is upright
// again, so a judged angle is taken modulo one turn. One definition for the rig's verdict, the
// monitor's summary and the tests.
#include <cmath>
#include <numbers>

namespace hil::rt {

// angle_rad wrapped to [-pi, pi) (pi itself maps to -pi). RT-safe.
inline double wrap_angle_rad(double angle_rad) noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  return angle_rad - kTwoPi * std::floor((angle_rad + std::numbers::pi) / kTwoPi);
}

}  // namespace hil::rt
