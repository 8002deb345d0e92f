#include "hil/plant/potentiometer_adc.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "config_text.hpp"

namespace hil::plant {
namespace {

const PotentiometerAdcParams& validated(const PotentiometerAdcParams& p) {
  if (p.bits < 1 || p.bits > 24) {
    throw std::invalid_argument("PotentiometerAdcParams: bits = " + std::to_string(p.bits) +
                                ": out of range; allowed [1, 24]");
  }
  if (!std::isfinite(p.value_at_zero) || !std::isfinite(p.value_at_full) ||
      p.value_at_zero == p.value_at_full) {
    throw std::invalid_argument(
        "PotentiometerAdcParams: value_at_full = " + config_text::format_number(p.value_at_full) +
        ": allowed finite and != value_at_zero (" + config_text::format_number(p.value_at_zero) +
        ")");
  }
  if (!(p.noise_std >= 0.0 && std::isfinite(p.noise_std))) {
    throw std::invalid_argument(
        "PotentiometerAdcParams: noise_std = " + config_text::format_number(p.noise_std) +
        ": out of range; allowed >= 0");
  }
  return p;
}

}  // namespace

PotentiometerAdcModel::PotentiometerAdcModel(const PotentiometerAdcParams& params)
    : params_(validated(params)),
      max_code_(static_cast<std::int32_t>((std::int64_t{1} << params.bits) - 1)),
      quantum_((params.value_at_full - params.value_at_zero) / static_cast<double>(max_code_)),
      codes_per_unit_(1.0 / quantum_) {}

double PotentiometerAdcModel::value(std::int32_t code) const noexcept {
  return params_.value_at_zero + static_cast<double>(code) * quantum_;
}

}  // namespace hil::plant
