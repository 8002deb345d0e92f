#pragma once
// Incremental quadrature encoder as the DUT's timer peripheral sees it: a count that steps once per
// quantum (2*pi / counts_per_rev) and wraps like an int32 register.
#include <cstdint>

namespace hil::plant {

struct EncoderParams {
  std::int32_t counts_per_rev;  // quadrature counts (4 x lines) per shaft revolution, > 0
};

class QuadratureEncoder {
 public:
  // Throws std::invalid_argument unless counts_per_rev > 0.
  explicit QuadratureEncoder(const EncoderParams& params);

  // RT-safe. floor(angle / quantum) wrapped to int32 (two's complement), 0 for NaN/inf.
  std::int32_t counts(double angle_rad) const noexcept;
  // The angle a count stands for: counts * quantum (an exact multiple of the quantum).
  double angle_rad(std::int32_t counts) const noexcept {
    return static_cast<double>(counts) * quantum_rad_;
  }
  double quantum_rad() const noexcept { return quantum_rad_; }
  std::int32_t counts_per_rev() const noexcept { return counts_per_rev_; }

 private:
  std::int32_t counts_per_rev_;
  double quantum_rad_;
  double counts_per_rad_;
};

}  // namespace hil::plant
