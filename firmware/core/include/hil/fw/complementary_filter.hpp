#pragma once
// Complementary filter of seed 002 eq. 60 on the raw MPU6050 registers:
//   psi = 0.98 (psi_prev + psi_dot_gyro dt) + 0.02 psi_acc,   psi_acc = atan2(a_x, a_z)
// The accelerometer's scale cancels in atan2, so only the gyro sensitivity is needed.
// Portable: no heap, no exceptions.
#include <cstdint>

namespace hil::fw {

struct ComplementaryFilterConfig {
  double gyro_weight = 0.98;        // the paper's 0.98
  double gyro_lsb_per_dps = 131.0;  // +-250 deg/s range
  double dt_s = 0.01;
  // psi_dot = gyro_sign * gyro_y: the paper's psi is positive leaning towards -x, which is a
  // negative rotation about the sensor's y axis.
  double gyro_sign = -1.0;

  // The MCU build's generated configuration is checked against the registry's with it.
  bool operator==(const ComplementaryFilterConfig&) const = default;
};

class ComplementaryFilter {
 public:
  explicit ComplementaryFilter(const ComplementaryFilterConfig& config) noexcept : cfg_(config) {}
  // One sample: returns the new angle estimate, rad. The first sample starts from psi_acc.
  double update(int16_t accel_x, int16_t accel_z, int16_t gyro_y) noexcept;
  double angle_rad() const noexcept { return psi_; }
  double rate_rad_s() const noexcept { return rate_; }
  void reset() noexcept {
    started_ = false;
    psi_ = 0;
    rate_ = 0;
  }

 private:
  ComplementaryFilterConfig cfg_;
  bool started_ = false;
  double psi_ = 0, rate_ = 0;
};

}  // namespace hil::fw
