#include "hil/plant/gaussian_noise.hpp"

#include <cmath>
#include <numbers>

namespace hil::plant {
namespace {
constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
  return (x << k) | (x >> (64 - k));
}
}  // namespace

void GaussianNoise::reseed(std::uint64_t seed) noexcept {
  // splitmix64 spreads any seed (even 0) over the 256-bit state.
  std::uint64_t z = seed;
  for (auto& word : s_) {
    z += 0x9E3779B97F4A7C15ULL;
    std::uint64_t x = z;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    word = x ^ (x >> 31);
  }
  has_spare_ = false;
}

std::uint64_t GaussianNoise::next() noexcept {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double GaussianNoise::uniform() noexcept {
  // 53 random bits, shifted off zero: (k + 0.5) / 2^53.
  return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53;
}

double GaussianNoise::standard_normal() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double radius = std::sqrt(-2.0 * std::log(uniform()));
  const double angle = 2.0 * std::numbers::pi * uniform();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

}  // namespace hil::plant
