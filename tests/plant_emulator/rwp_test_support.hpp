#pragma once
// Shared helpers for the reaction-wheel-pendulum tests.
#include <array>
#include <cstddef>

#include "hil/plant/reaction_wheel_pendulum.hpp"

namespace hil::plant::test {

// Paper parameters with every friction removed (an ideal, conservative mechanism).
inline RwpParams frictionless_params() {
  RwpParams p;
  p.pivot_friction_Nms = 0.0;
  p.motor_friction_Nms = 0.0;
  return p;
}

inline ReactionWheelPendulum make_rwp(const RwpParams& params, const std::array<double, 4>& x0) {
  ReactionWheelPendulum plant{params};
  plant.reset(x0);
  return plant;
}

// Duty of a test input: +-0.8 square wave of 100 ms period, changing on whole milliseconds.
inline double square_wave_duty(std::size_t step, std::size_t steps_per_ms) {
  return ((step / steps_per_ms) / 50) % 2 == 0 ? 0.8 : -0.8;
}

}  // namespace hil::plant::test
