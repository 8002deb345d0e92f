#include "hil/fw/complementary_filter.hpp"

#include <cmath>

namespace hil::fw {

double ComplementaryFilter::update(int16_t accel_x, int16_t accel_z, int16_t gyro_y) noexcept {
  constexpr double kRadPerDeg = 0.017453292519943295;
  const double psi_acc = std::atan2(static_cast<double>(accel_x), static_cast<double>(accel_z));
  rate_ = cfg_.gyro_sign * static_cast<double>(gyro_y) / cfg_.gyro_lsb_per_dps * kRadPerDeg;
  if (!started_) {
    psi_ = psi_acc;
    started_ = true;
    return psi_;
  }
  psi_ = cfg_.gyro_weight * (psi_ + rate_ * cfg_.dt_s) + (1.0 - cfg_.gyro_weight) * psi_acc;
  return psi_;
}

}  // namespace hil::fw
