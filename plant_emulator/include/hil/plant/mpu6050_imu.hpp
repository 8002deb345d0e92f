#pragma once
// MPU6050-style 6-axis IMU as the DUT reads it over I2C: raw signed 16-bit accelerometer and gyro
// registers. The sensor samples at sample_rate_hz and holds the registers in between.
//
//   raw = sat_int16(round((true + bias + noise) * sensitivity))
//   sensitivity: accel 16384 / 8192 / 4096 / 2048 LSB/g at +-2 / 4 / 8 / 16 g,
//                gyro 131 / 65.5 / 32.8 / 16.4 LSB/(deg/s) at +-250 / 500 / 1000 / 2000 deg/s
//   noise: white, std = noise density * sqrt(noise bandwidth) per sample
//
// The accelerometer measures specific force (acceleration minus gravity) in the sensor frame,
// m/s^2; the gyro the angular rate in the sensor frame, rad/s. Defaults are ideal (no noise, no
// bias); the datasheet figures are 400 ug/sqrt(Hz) and 0.005 (deg/s)/sqrt(Hz).
#include <array>
#include <cstdint>

#include "hil/plant/gaussian_noise.hpp"

namespace hil::plant {

struct Mpu6050Params {
  double accel_full_scale_g = 2.0;           // 2 | 4 | 8 | 16
  double gyro_full_scale_dps = 250.0;        // 250 | 500 | 1000 | 2000
  double accel_noise_density_g_rtHz = 0.0;   // [0, 1]
  double gyro_noise_density_dps_rtHz = 0.0;  // [0, 10]
  std::array<double, 3> accel_bias_g{};      // each [-16, 16]
  std::array<double, 3> gyro_bias_dps{};     // each [-2000, 2000]
  double sample_rate_hz = 1000.0;            // (0, 1e5]
  double noise_bandwidth_hz = 0.0;           // [0, 1e5]; 0 = sample_rate_hz / 2 (Nyquist)
  double gravity_m_s2 = 9.80665;             // what 1 g means to the sensor
  std::uint64_t noise_seed = 1;
};

// The sensor's mutable part: sample clock, noise generator and the registers. Plain data, so
// that a plant can snapshot it; only Mpu6050Model changes it.
class Mpu6050State {
 public:
  const std::array<std::int16_t, 3>& accel_raw() const noexcept { return accel_raw_; }
  const std::array<std::int16_t, 3>& gyro_raw() const noexcept { return gyro_raw_; }

 private:
  friend class Mpu6050Model;
  double next_sample_s_ = 0.0;
  GaussianNoise noise_;
  std::array<std::int16_t, 3> accel_raw_{};
  std::array<std::int16_t, 3> gyro_raw_{};
};

// The sensor's constants (parameters, sensitivities, noise levels); several plants may share one.
class Mpu6050Model {
 public:
  static constexpr double kAccelLsbPerGAt2g = 16384.0;
  static constexpr double kGyroLsbPerDpsAt250 = 131.0;

  // Throws std::invalid_argument naming the field and the allowed values.
  explicit Mpu6050Model(const Mpu6050Params& params = Mpu6050Params{});

  // Registers 0, sample clock at t = 0, noise generator seeded.
  Mpu6050State initial_state() const noexcept;
  // RT-safe. Offers the true signals at time_s; the registers change only when a sample instant
  // (k / sample_rate_hz) has been reached since the last sample.
  void update(Mpu6050State& state, double time_s, const std::array<double, 3>& specific_force_m_s2,
              const std::array<double, 3>& angular_rate_rad_s) const noexcept;
  // RT-safe. Whether update(time_s, ...) would sample: a plant evaluates the true signals only
  // then (the registers hold in between).
  bool sample_due(const Mpu6050State& state, double time_s) const noexcept {
    // A small tolerance so that float time accumulation does not skip a sample instant.
    return !(time_s + 1e-9 * sample_period_s_ < state.next_sample_s_);
  }
  // RT-safe. Samples now regardless of the sample clock.
  void sample(Mpu6050State& state, const std::array<double, 3>& specific_force_m_s2,
              const std::array<double, 3>& angular_rate_rad_s) const noexcept;
  // RT-safe. Registers to 0, sample clock to t = 0, noise generator re-seeded.
  void reset(Mpu6050State& state) const noexcept;

  double accel_lsb_per_m_s2() const noexcept { return accel_lsb_per_m_s2_; }
  double gyro_lsb_per_rad_s() const noexcept { return gyro_lsb_per_rad_s_; }
  double accel_noise_std_m_s2() const noexcept { return accel_noise_std_m_s2_; }
  double gyro_noise_std_rad_s() const noexcept { return gyro_noise_std_rad_s_; }
  const Mpu6050Params& params() const noexcept { return params_; }

  // RT-safe. round(value * lsb) saturated to [-32768, 32767]; 0 for NaN.
  static std::int16_t to_register(double value, double lsb_per_unit) noexcept;

 private:
  Mpu6050Params params_;
  double accel_lsb_per_m_s2_;
  double gyro_lsb_per_rad_s_;
  double accel_noise_std_m_s2_;
  double gyro_noise_std_rad_s_;
  double sample_period_s_;
};

// A sensor with its own state, for use outside a plant.
class Mpu6050Imu {
 public:
  static constexpr double kAccelLsbPerGAt2g = Mpu6050Model::kAccelLsbPerGAt2g;
  static constexpr double kGyroLsbPerDpsAt250 = Mpu6050Model::kGyroLsbPerDpsAt250;

  explicit Mpu6050Imu(const Mpu6050Params& params = Mpu6050Params{})
      : model_(params), state_(model_.initial_state()) {}

  void update(double time_s, const std::array<double, 3>& specific_force_m_s2,
              const std::array<double, 3>& angular_rate_rad_s) noexcept {
    model_.update(state_, time_s, specific_force_m_s2, angular_rate_rad_s);
  }
  bool sample_due(double time_s) const noexcept { return model_.sample_due(state_, time_s); }
  void sample(const std::array<double, 3>& specific_force_m_s2,
              const std::array<double, 3>& angular_rate_rad_s) noexcept {
    model_.sample(state_, specific_force_m_s2, angular_rate_rad_s);
  }
  void reset() noexcept { model_.reset(state_); }

  const std::array<std::int16_t, 3>& accel_raw() const noexcept { return state_.accel_raw(); }
  const std::array<std::int16_t, 3>& gyro_raw() const noexcept { return state_.gyro_raw(); }
  double accel_lsb_per_m_s2() const noexcept { return model_.accel_lsb_per_m_s2(); }
  double gyro_lsb_per_rad_s() const noexcept { return model_.gyro_lsb_per_rad_s(); }
  double accel_noise_std_m_s2() const noexcept { return model_.accel_noise_std_m_s2(); }
  double gyro_noise_std_rad_s() const noexcept { return model_.gyro_noise_std_rad_s(); }
  const Mpu6050Params& params() const noexcept { return model_.params(); }
  const Mpu6050Model& model() const noexcept { return model_; }
  static std::int16_t to_register(double value, double lsb_per_unit) noexcept {
    return Mpu6050Model::to_register(value, lsb_per_unit);
  }

 private:
  Mpu6050Model model_;
  Mpu6050State state_;
};

}  // namespace hil::plant
