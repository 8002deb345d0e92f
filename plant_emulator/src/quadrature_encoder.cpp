#include "hil/plant/quadrature_encoder.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hil::plant {

namespace {
std::int32_t divisor(EncoderDecoding decoding) {
  switch (decoding) {
    case EncoderDecoding::kX1:
      return 4;
    case EncoderDecoding::kX2:
      return 2;
    case EncoderDecoding::kX4:
      return 1;
  }
  return 1;
}

std::int32_t decoded(const EncoderParams& params) {
  if (params.counts_per_rev <= 0) {
    throw std::invalid_argument(
        "EncoderParams: counts_per_rev = " + std::to_string(params.counts_per_rev) +
        ": out of range; allowed >= 1");
  }
  const std::int32_t d = divisor(params.decoding);
  if (params.counts_per_rev % d != 0) {
    throw std::invalid_argument(
        "EncoderParams: counts_per_rev = " + std::to_string(params.counts_per_rev) +
        ": not divisible by " + std::to_string(d) + "; allowed a multiple of 4 (x1) or 2 (x2)");
  }
  return params.counts_per_rev / d;
}
}  // namespace

QuadratureEncoder::QuadratureEncoder(const EncoderParams& params)
    : counts_per_rev_(params.counts_per_rev),
      decoded_counts_per_rev_(decoded(params)),
      quantum_rad_(2.0 * std::numbers::pi / static_cast<double>(decoded_counts_per_rev_)),
      x4_counts_per_rad_(static_cast<double>(params.counts_per_rev) / (2.0 * std::numbers::pi)),
      counts_per_rad_(static_cast<double>(decoded_counts_per_rev_) / (2.0 * std::numbers::pi)) {}

bool QuadratureEncoder::index_pulse(double angle_rad) const noexcept {
  const double x4 = std::floor(angle_rad * x4_counts_per_rad_);
  if (!std::isfinite(x4)) return false;
  double within = std::fmod(x4, static_cast<double>(counts_per_rev_));
  if (within < 0.0) within += static_cast<double>(counts_per_rev_);
  return within == 0.0;
}

}  // namespace hil::plant
