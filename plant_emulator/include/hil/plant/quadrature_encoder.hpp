#pragma once
// Incremental quadrature encoder as the DUT's timer peripheral sees it: a count that steps once per
// quantum and wraps like an int32 register. counts_per_rev is the x4 count (4 x lines); x2 decoding
// counts every second edge (counts_per_rev / 2 per rev), x1 only the rising edges of channel A
// (counts_per_rev / 4). The index pulse is high during the first x4 quantum of each revolution.
#include <cstdint>

namespace hil::plant {

enum class EncoderDecoding : std::uint8_t { kX1, kX2, kX4 };

struct EncoderParams {
  std::int32_t counts_per_rev;  // quadrature counts (4 x lines) per shaft revolution, > 0
  EncoderDecoding decoding = EncoderDecoding::kX4;
};

class QuadratureEncoder {
 public:
  // Throws std::invalid_argument unless counts_per_rev > 0 and, for x1 / x2, divisible by 4 / 2.
  explicit QuadratureEncoder(const EncoderParams& params);

  // RT-safe. floor(angle / quantum) wrapped to int32 (two's complement), 0 for NaN/inf.
  std::int32_t counts(double angle_rad) const noexcept;
  // RT-safe. True while the shaft is in the first x4 quantum of a revolution, [0, 2 pi / cpr).
  bool index_pulse(double angle_rad) const noexcept;
  // The angle a count stands for: counts * quantum (an exact multiple of the quantum).
  double angle_rad(std::int32_t counts) const noexcept {
    return static_cast<double>(counts) * quantum_rad_;
  }
  double quantum_rad() const noexcept { return quantum_rad_; }
  std::int32_t counts_per_rev() const noexcept { return counts_per_rev_; }
  // Counts per revolution after decoding (counts_per_rev, / 2 or / 4).
  std::int32_t decoded_counts_per_rev() const noexcept { return decoded_counts_per_rev_; }

 private:
  std::int32_t counts_per_rev_;
  std::int32_t decoded_counts_per_rev_;
  double quantum_rad_;
  double x4_counts_per_rad_;
  double counts_per_rad_;
};

}  // namespace hil::plant
