#pragma once
// Incremental quadrature encoder as the DUT's timer peripheral sees it: a count that steps once per
// quantum and wraps like an int32 register. counts_per_rev is the x4 count (4 x lines); x2 decoding
// counts every second edge (counts_per_rev / 2 per rev), x1 only the rising edges of channel A
// (counts_per_rev / 4). The index pulse is high during the first x4 quantum of each revolution.
#include <cmath>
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

  // RT-safe. floor(angle / quantum) wrapped to int32 (two's complement), 0 for NaN/inf. Inline:
  // the plants read their encoders after every step.
  std::int32_t counts(double angle_rad) const noexcept {
    const double whole_counts = std::floor(angle_rad * counts_per_rad_);
    if (!std::isfinite(whole_counts)) return 0;
    // Reduce modulo 2^32 in floating point (fmod is exact), so no integer conversion can overflow
    // at any angle; then [0, 2^32) -> uint32 -> int32 is the two's complement wrap of the register.
    constexpr double kTwoPow32 = 4294967296.0;
    double wrapped = std::fmod(whole_counts, kTwoPow32);
    if (wrapped < 0.0) wrapped += kTwoPow32;
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(wrapped));
  }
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
