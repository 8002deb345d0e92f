#include "hil/plant/mpu6050_imu.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "config_text.hpp"

namespace hil::plant {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

[[noreturn]] void reject(const std::string& field, double value, const std::string& allowed) {
  throw std::invalid_argument("Mpu6050Params: " + field + " = " +
                              config_text::format_number(value) + ": out of range; allowed " +
                              allowed);
}

double accel_lsb_per_g(double full_scale_g) {
  if (full_scale_g == 2.0 || full_scale_g == 4.0 || full_scale_g == 8.0 || full_scale_g == 16.0) {
    return Mpu6050Model::kAccelLsbPerGAt2g * 2.0 / full_scale_g;
  }
  reject("accel_full_scale_g", full_scale_g, "2 | 4 | 8 | 16");
}

double gyro_lsb_per_dps(double full_scale_dps) {
  // The datasheet rounds: 131, 65.5, 32.8, 16.4 LSB/(deg/s).
  if (full_scale_dps == 250.0) return 131.0;
  if (full_scale_dps == 500.0) return 65.5;
  if (full_scale_dps == 1000.0) return 32.8;
  if (full_scale_dps == 2000.0) return 16.4;
  reject("gyro_full_scale_dps", full_scale_dps, "250 | 500 | 1000 | 2000");
}

const Mpu6050Params& validated(const Mpu6050Params& p) {
  using config_text::Range;
  const auto check = [](const char* name, double v, Range r) {
    if (!r.contains(v)) reject(name, v, r.text());
  };
  check("accel_noise_density_g_rtHz", p.accel_noise_density_g_rtHz, Range::closed(0, 1));
  check("gyro_noise_density_dps_rtHz", p.gyro_noise_density_dps_rtHz, Range::closed(0, 10));
  for (const double b : p.accel_bias_g) check("accel_bias_g", b, Range::closed(-16, 16));
  for (const double b : p.gyro_bias_dps) check("gyro_bias_dps", b, Range::closed(-2000, 2000));
  check("sample_rate_hz", p.sample_rate_hz, Range::left_open(0, 1e5));
  check("noise_bandwidth_hz", p.noise_bandwidth_hz, Range::closed(0, 1e5));
  check("gravity_m_s2", p.gravity_m_s2, Range::left_open(0, 100));
  return p;
}

}  // namespace

Mpu6050Model::Mpu6050Model(const Mpu6050Params& params)
    : params_(validated(params)),
      accel_lsb_per_m_s2_(accel_lsb_per_g(params.accel_full_scale_g) / params.gravity_m_s2),
      gyro_lsb_per_rad_s_(gyro_lsb_per_dps(params.gyro_full_scale_dps) * kDegPerRad),
      accel_noise_std_m_s2_(0.0),
      gyro_noise_std_rad_s_(0.0),
      sample_period_s_(1.0 / params.sample_rate_hz) {
  const double bandwidth_hz =
      params.noise_bandwidth_hz > 0.0 ? params.noise_bandwidth_hz : 0.5 * params.sample_rate_hz;
  accel_noise_std_m_s2_ =
      params.accel_noise_density_g_rtHz * params.gravity_m_s2 * std::sqrt(bandwidth_hz);
  gyro_noise_std_rad_s_ = params.gyro_noise_density_dps_rtHz / kDegPerRad * std::sqrt(bandwidth_hz);
}

std::int16_t Mpu6050Model::to_register(double value, double lsb_per_unit) noexcept {
  const double counts = std::round(value * lsb_per_unit);
  if (std::isnan(counts)) return 0;
  if (counts >= 32767.0) return 32767;
  if (counts <= -32768.0) return -32768;
  return static_cast<std::int16_t>(counts);
}

void Mpu6050Model::sample(Mpu6050State& state, const std::array<double, 3>& specific_force_m_s2,
                          const std::array<double, 3>& angular_rate_rad_s) const noexcept {
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const double accel = specific_force_m_s2[axis] +
                         params_.accel_bias_g[axis] * params_.gravity_m_s2 +
                         state.noise_.sample(accel_noise_std_m_s2_);
    const double rate = angular_rate_rad_s[axis] + params_.gyro_bias_dps[axis] / kDegPerRad +
                        state.noise_.sample(gyro_noise_std_rad_s_);
    state.accel_raw_[axis] = to_register(accel, accel_lsb_per_m_s2_);
    state.gyro_raw_[axis] = to_register(rate, gyro_lsb_per_rad_s_);
  }
}

void Mpu6050Model::update(Mpu6050State& state, double time_s,
                          const std::array<double, 3>& specific_force_m_s2,
                          const std::array<double, 3>& angular_rate_rad_s) const noexcept {
  if (!sample_due(state, time_s)) return;
  sample(state, specific_force_m_s2, angular_rate_rad_s);
  state.next_sample_s_ = (std::floor(time_s / sample_period_s_ + 1e-9) + 1.0) * sample_period_s_;
}

Mpu6050State Mpu6050Model::initial_state() const noexcept {
  Mpu6050State state;
  reset(state);
  return state;
}

void Mpu6050Model::reset(Mpu6050State& state) const noexcept {
  state.accel_raw_ = {};
  state.gyro_raw_ = {};
  state.next_sample_s_ = 0.0;
  state.noise_.reseed(params_.noise_seed);
}

}  // namespace hil::plant
