#include "hil/plant/quadrature_encoder.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hil::plant {

QuadratureEncoder::QuadratureEncoder(const EncoderParams& params)
    : counts_per_rev_(params.counts_per_rev),
      quantum_rad_(2.0 * std::numbers::pi / static_cast<double>(params.counts_per_rev)),
      counts_per_rad_(static_cast<double>(params.counts_per_rev) / (2.0 * std::numbers::pi)) {
  if (params.counts_per_rev <= 0) {
    throw std::invalid_argument(
        "EncoderParams: counts_per_rev = " + std::to_string(params.counts_per_rev) +
        ": out of range; allowed >= 1");
  }
}

std::int32_t QuadratureEncoder::counts(double angle_rad) const noexcept {
  const double whole_counts = std::floor(angle_rad * counts_per_rad_);
  if (!std::isfinite(whole_counts)) return 0;
  // Reduce modulo 2^32 in floating point (fmod is exact), so no integer conversion can overflow at
  // any angle; then [0, 2^32) -> uint32 -> int32 is the two's complement wrap of the register.
  constexpr double kTwoPow32 = 4294967296.0;
  double wrapped = std::fmod(whole_counts, kTwoPow32);
  if (wrapped < 0.0) wrapped += kTwoPow32;
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(wrapped));
}

}  // namespace hil::plant
