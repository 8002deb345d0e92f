#include "hil/link/frames.hpp"

#include <cmath>

namespace hil::link {

int16_t duty_to_q15(double duty) noexcept {
  if (std::isnan(duty)) return 0;
  const double clamped = duty > 1.0 ? 1.0 : (duty < -1.0 ? -1.0 : duty);
  return static_cast<int16_t>(std::lround(clamped * kDutyQ15Max));
}

double duty_from_q15(int16_t q) noexcept {
  const int value = q < -kDutyQ15Max ? -kDutyQ15Max : q;
  return static_cast<double>(value) / kDutyQ15Max;
}

}  // namespace hil::link
