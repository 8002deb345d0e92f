#pragma once
// A potentiometer read by an ADC: a physical quantity (cart position, angle, battery voltage behind
// a divider) mapped linearly onto the converter's codes.
//
//   code = clamp(round((value + noise - value_at_zero) / (value_at_full - value_at_zero)
//                      * (2^bits - 1)), 0, 2^bits - 1)
//
// value_at_full may be below value_at_zero (a potentiometer wired the other way). Defaults are
// ideal (no noise): a 12-bit converter over [-1, 1].
#include <cmath>
#include <cstdint>

#include "hil/plant/gaussian_noise.hpp"

namespace hil::plant {

struct PotentiometerAdcParams {
  std::int32_t bits = 12;       // [1, 24]
  double value_at_zero = -1.0;  // quantity that gives code 0 (SI unit of the quantity)
  double value_at_full = 1.0;   // quantity that gives code 2^bits - 1; != value_at_zero
  double noise_std = 0.0;       // white noise on the quantity, same unit, >= 0
  std::uint64_t noise_seed = 1;
};

// The converter's constants; its only mutable part is the noise generator (GaussianNoise), which
// a plant keeps with its state so that a snapshot covers it.
class PotentiometerAdcModel {
 public:
  // Throws std::invalid_argument naming the field and the allowed range.
  explicit PotentiometerAdcModel(const PotentiometerAdcParams& params = PotentiometerAdcParams{});

  // The noise generator as seeded by params().noise_seed.
  GaussianNoise initial_noise() const noexcept { return GaussianNoise{params_.noise_seed}; }
  // RT-safe. Converts (draws one noise sample from noise when noise_std > 0). Inline: the plants
  // convert after every step.
  std::int32_t convert(GaussianNoise& noise, double value) const noexcept {
    const double code = std::round(
        (value + noise.sample(params_.noise_std) - params_.value_at_zero) * codes_per_unit_);
    if (std::isnan(code) || code <= 0.0) return 0;
    if (code >= static_cast<double>(max_code_)) return max_code_;
    return static_cast<std::int32_t>(code);
  }
  // RT-safe. The quantity a code stands for (no noise).
  double value(std::int32_t code) const noexcept;
  double quantum() const noexcept { return quantum_; }  // quantity per code (signed)
  std::int32_t max_code() const noexcept { return max_code_; }
  const PotentiometerAdcParams& params() const noexcept { return params_; }

 private:
  PotentiometerAdcParams params_;
  std::int32_t max_code_;
  double quantum_;
  double codes_per_unit_;
};

// A converter with its own noise generator, for use outside a plant.
class PotentiometerAdc {
 public:
  explicit PotentiometerAdc(const PotentiometerAdcParams& params = PotentiometerAdcParams{})
      : model_(params), noise_(model_.initial_noise()) {}

  // RT-safe. Converts (draws one noise sample when noise_std > 0).
  std::int32_t convert(double value) noexcept { return model_.convert(noise_, value); }
  double value(std::int32_t code) const noexcept { return model_.value(code); }
  double quantum() const noexcept { return model_.quantum(); }
  std::int32_t max_code() const noexcept { return model_.max_code(); }
  void reseed() noexcept { noise_ = model_.initial_noise(); }
  const PotentiometerAdcParams& params() const noexcept { return model_.params(); }
  const PotentiometerAdcModel& model() const noexcept { return model_; }

 private:
  PotentiometerAdcModel model_;
  GaussianNoise noise_;
};

}  // namespace hil::plant
