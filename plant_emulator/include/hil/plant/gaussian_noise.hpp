#pragma once
// Seeded Gaussian noise for sensor models: xoshiro256** with Box-Muller. Deterministic for a seed
// on every platform (std::normal_distribution is not specified bit-for-bit), allocation-free.
#include <cstdint>

namespace hil::plant {

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed = 1) noexcept { reseed(seed); }
  void reseed(std::uint64_t seed) noexcept;

  // RT-safe. Uniform in (0, 1).
  double uniform() noexcept;
  // RT-safe. Standard normal N(0, 1).
  double standard_normal() noexcept;
  // RT-safe. N(0, std_dev^2); returns exactly 0 (and draws nothing) when std_dev == 0.
  double sample(double std_dev) noexcept {
    return std_dev == 0.0 ? 0.0 : std_dev * standard_normal();
  }

 private:
  std::uint64_t next() noexcept;
  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace hil::plant
