// The reusable parts: defaults are ideal, every imperfection does what its parameter says.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

#include "hil/plant/backlash.hpp"
#include "hil/plant/dc_motor.hpp"
#include "hil/plant/gaussian_noise.hpp"
#include "hil/plant/h_bridge.hpp"
#include "hil/plant/mpu6050_imu.hpp"
#include "hil/plant/potentiometer_adc.hpp"
#include "hil/plant/quadrature_encoder.hpp"

namespace hil::plant {
namespace {

constexpr double kPi = std::numbers::pi;

// Mean and standard deviation of n samples of f().
template <class F>
std::array<double, 2> statistics(int n, F f) {
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = f();
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n;
  return {mean, std::sqrt(sum2 / n - mean * mean)};
}

TEST(DcMotor, DefaultsAreIdealAndQuasiStaticCurrentIsOhmsLaw) {
  const DcMotorParams defaults;
  EXPECT_EQ(defaults.inductance_H, 0.0);
  EXPECT_EQ(defaults.viscous_friction_Nms, 0.0);
  EXPECT_EQ(defaults.coulomb_friction_Nm, 0.0);
  DcMotorParams p;
  p.resistance_ohm = 2.0;
  p.torque_constant_Nm_A = 0.05;
  p.back_emf_V_s = 0.05;
  p.gear_ratio = 10.0;
  const DcMotor motor{p};
  // i = (V - n K_e w) / R; tau = n K_t i.
  EXPECT_DOUBLE_EQ(motor.current_A(12.0, 4.0, false), (12.0 - 10 * 0.05 * 4.0) / 2.0);
  EXPECT_DOUBLE_EQ(motor.output_torque_Nm(1.5, 3.0), 10 * 0.05 * 1.5);
  EXPECT_EQ(motor.current_A(12.0, 4.0, true), 0.0);
  EXPECT_FALSE(motor.has_inductance());
}

TEST(DcMotor, InductanceRelaxesToTheQuasiStaticCurrent) {
  DcMotorParams p;
  p.resistance_ohm = 2.0;
  p.inductance_H = 2e-3;  // L/R = 1 ms
  const DcMotor motor{p};
  double i = 0.0;
  for (int k = 0; k < 20000; ++k) i += 1e-6 * motor.current_rate_A_s(6.0, i, 10.0);  // 20 ms
  EXPECT_NEAR(i, motor.current_A(6.0, 10.0, false), 1e-6);
  EXPECT_TRUE(motor.has_inductance());
}

TEST(DcMotor, FrictionIsViscousPlusSmoothedCoulomb) {
  DcMotorParams p;
  p.viscous_friction_Nms = 0.1;
  p.coulomb_friction_Nm = 0.02;
  const DcMotor motor{p};
  EXPECT_NEAR(motor.friction_torque_Nm(2.0), 0.2 + 0.02, 1e-12);
  EXPECT_NEAR(motor.friction_torque_Nm(-2.0), -0.2 - 0.02, 1e-12);
  EXPECT_EQ(motor.friction_torque_Nm(0.0), 0.0);
  p.resistance_ohm = -1.0;
  EXPECT_THROW(DcMotor{p}, std::invalid_argument);
}

TEST(HBridgeImperfections, DeadZoneAndDeadTime) {
  HBridgeParams p;
  p.supply_V = 10.0;
  p.dead_zone_duty = 0.05;
  p.dead_time_s = 1e-6;
  p.pwm_frequency_hz = 20000.0;  // loses 0.02 of duty
  HBridge bridge{p};
  bridge.set_duty(0.04);
  EXPECT_EQ(bridge.voltage_V(), 0.0);
  bridge.set_duty(0.5);
  EXPECT_NEAR(bridge.voltage_V(), 10.0 * 0.48, 1e-12);
  bridge.set_duty(-0.5);
  EXPECT_NEAR(bridge.voltage_V(), -10.0 * 0.48, 1e-12);
  bridge.set_supply_V(7.4);  // a battery that sagged
  EXPECT_NEAR(bridge.voltage_V(), -7.4 * 0.48, 1e-12);
  p.dead_time_s = 1e-4;  // two PWM periods: impossible
  EXPECT_THROW(HBridge{p}, std::invalid_argument);
}

TEST(HBridgeImperfections, IdealByDefault) {
  HBridge bridge{HBridgeParams{}};
  bridge.set_duty(0.123);
  EXPECT_EQ(bridge.effective_duty(), 0.123);
  EXPECT_EQ(bridge.voltage_V(), 24.0 * 0.123);
}

TEST(QuadratureDecoding, X1X2X4CountsAndIndexPulse) {
  const QuadratureEncoder x4{EncoderParams{400, EncoderDecoding::kX4}};
  const QuadratureEncoder x2{EncoderParams{400, EncoderDecoding::kX2}};
  const QuadratureEncoder x1{EncoderParams{400, EncoderDecoding::kX1}};
  const double one_turn = 2.0 * kPi;
  EXPECT_EQ(x4.counts(one_turn * 1.0000001), 400);
  EXPECT_EQ(x2.counts(one_turn * 1.0000001), 200);
  EXPECT_EQ(x1.counts(one_turn * 1.0000001), 100);
  EXPECT_EQ(x1.decoded_counts_per_rev(), 100);
  // x1 steps once per line: 3.9 x4 counts is still 0 lines.
  EXPECT_EQ(x1.counts(3.9 * x4.quantum_rad()), 0);
  EXPECT_EQ(x1.counts(4.1 * x4.quantum_rad()), 1);
  // The index is high during the first x4 quantum of every turn, and nowhere else.
  EXPECT_TRUE(x4.index_pulse(0.5 * x4.quantum_rad()));
  EXPECT_TRUE(x4.index_pulse(3 * one_turn + 0.5 * x4.quantum_rad()));
  EXPECT_TRUE(x4.index_pulse(-one_turn + 0.5 * x4.quantum_rad()));
  EXPECT_FALSE(x4.index_pulse(1.5 * x4.quantum_rad()));
  EXPECT_FALSE(x4.index_pulse(-0.5 * x4.quantum_rad()));
  EXPECT_THROW(QuadratureEncoder(EncoderParams{402, EncoderDecoding::kX1}), std::invalid_argument);
}

TEST(QuadratureDecoding, CountsAreExactMultiplesOfTheQuantum) {
  for (const auto decoding : {EncoderDecoding::kX1, EncoderDecoding::kX2, EncoderDecoding::kX4}) {
    const QuadratureEncoder enc{EncoderParams{2048, decoding}};
    GaussianNoise rng{7};
    for (int i = 0; i < 10000; ++i) {
      const double angle = 40.0 * (rng.uniform() - 0.5);
      const std::int32_t c = enc.counts(angle);
      const double quantised = enc.angle_rad(c);
      // The angle a count stands for is c quanta (to rounding), and lies within one quantum below.
      ASSERT_EQ(quantised, static_cast<double>(c) * enc.quantum_rad());
      ASSERT_EQ(std::lround(quantised / enc.quantum_rad()), c);
      ASSERT_LT(std::abs(std::remainder(quantised, enc.quantum_rad())),
                1e-12 * enc.quantum_rad() * (1 + std::abs(c)));
      ASSERT_LE(quantised, angle);
      ASSERT_GT(quantised + enc.quantum_rad(), angle);
    }
  }
}

TEST(Mpu6050, RegistersSaturateAtTheConfiguredFullScale) {
  for (const double fs : {2.0, 4.0, 8.0, 16.0}) {
    Mpu6050Params p;
    p.accel_full_scale_g = fs;
    Mpu6050Imu imu{p};
    const double g = p.gravity_m_s2;
    imu.sample({0.5 * fs * g, 2.0 * fs * g, -2.0 * fs * g}, {0, 0, 0});
    EXPECT_EQ(imu.accel_raw()[0],
              static_cast<std::int16_t>(std::lround(16384.0 * 2.0 / fs * 0.5 * fs)));
    EXPECT_EQ(imu.accel_raw()[1], 32767) << fs;
    EXPECT_EQ(imu.accel_raw()[2], -32768) << fs;
  }
  for (const double fs : {250.0, 500.0, 1000.0, 2000.0}) {
    Mpu6050Params p;
    p.gyro_full_scale_dps = fs;
    Mpu6050Imu imu{p};
    const double rad = kPi / 180.0;
    imu.sample({0, 0, 0}, {0.5 * fs * rad, 1.01 * fs * rad, -1.01 * fs * rad});
    EXPECT_NEAR(imu.gyro_raw()[0], 16384, 40) << fs;  // half scale
    EXPECT_EQ(imu.gyro_raw()[1], 32767) << fs;
    EXPECT_EQ(imu.gyro_raw()[2], -32768) << fs;
  }
  Mpu6050Params bad;
  bad.accel_full_scale_g = 3.0;
  EXPECT_THROW(Mpu6050Imu{bad}, std::invalid_argument);
}

TEST(Mpu6050, SamplesOnlyAtItsSampleRate) {
  Mpu6050Params p;
  p.sample_rate_hz = 1000.0;
  Mpu6050Imu imu{p};
  imu.update(0.0, {1.0, 0, 0}, {0, 0, 0});
  const auto first = imu.accel_raw()[0];
  imu.update(0.0005, {2.0, 0, 0}, {0, 0, 0});  // between samples: held
  EXPECT_EQ(imu.accel_raw()[0], first);
  imu.update(0.001, {2.0, 0, 0}, {0, 0, 0});
  EXPECT_NE(imu.accel_raw()[0], first);
}

TEST(Mpu6050, NoiseAndBiasStatisticsMatchTheParameters) {
  Mpu6050Params p;
  p.accel_full_scale_g = 16.0;            // coarse LSB: checks the statistics survive quantisation
  p.accel_noise_density_g_rtHz = 400e-6;  // datasheet
  p.gyro_noise_density_dps_rtHz = 0.005;
  p.accel_bias_g = {0.05, 0.0, 0.0};
  p.gyro_bias_dps = {0.0, 2.0, 0.0};
  p.sample_rate_hz = 1000.0;
  p.noise_bandwidth_hz = 5000.0;  // std = density * sqrt(5 kHz)
  Mpu6050Imu imu{p};
  const double accel_std_counts = imu.accel_noise_std_m_s2() * imu.accel_lsb_per_m_s2();
  const double gyro_std_counts = imu.gyro_noise_std_rad_s() * imu.gyro_lsb_per_rad_s();
  ASSERT_NEAR(accel_std_counts, 400e-6 * std::sqrt(5000.0) * 2048.0, 1e-9);
  std::array<double, 2> gyro_stats{};
  const auto accel_stats = statistics(100000, [&] {
    imu.sample({0, 0, 0}, {0, 0, 0});
    return static_cast<double>(imu.accel_raw()[0]);
  });
  imu.reset();
  gyro_stats = statistics(100000, [&] {
    imu.sample({0, 0, 0}, {0, 0, 0});
    return static_cast<double>(imu.gyro_raw()[1]);
  });
  const double accel_bias_counts = 0.05 * 2048.0;
  const double gyro_bias_counts = 2.0 * 131.0;
  EXPECT_NEAR(accel_stats[0], accel_bias_counts, 0.05 * accel_bias_counts);
  EXPECT_NEAR(accel_stats[1], accel_std_counts, 0.05 * accel_std_counts);
  EXPECT_NEAR(gyro_stats[0], gyro_bias_counts, 0.05 * gyro_bias_counts);
  EXPECT_NEAR(gyro_stats[1], gyro_std_counts, 0.05 * gyro_std_counts);
}

TEST(Mpu6050, IdealByDefault) {
  Mpu6050Imu imu{Mpu6050Params{}};
  imu.sample({0.0, 0.0, 9.80665}, {0.0, 0.0, 0.0});
  EXPECT_EQ(imu.accel_raw()[2], 16384);
  EXPECT_EQ(imu.accel_raw()[0], 0);
  EXPECT_EQ(imu.gyro_raw()[1], 0);
}

TEST(PotentiometerAdcTest, CodesClampAndNoiseStatistics) {
  PotentiometerAdcParams p{12, -0.3, 0.3, 0.0, 5};
  PotentiometerAdc adc{p};
  EXPECT_EQ(adc.convert(-0.3), 0);
  EXPECT_EQ(adc.convert(0.3), 4095);
  EXPECT_EQ(adc.convert(5.0), 4095);
  EXPECT_EQ(adc.convert(-5.0), 0);
  EXPECT_NEAR(adc.value(adc.convert(0.1)), 0.1, 0.5 * adc.quantum());
  p.noise_std = 0.003;  // 20 codes
  PotentiometerAdc noisy{p};
  const double centre_code = (0.05 + 0.3) / noisy.quantum();
  const auto stats = statistics(100000, [&] { return static_cast<double>(noisy.convert(0.05)); });
  EXPECT_NEAR(stats[0], centre_code, 0.05 * centre_code);
  const double std_codes = 0.003 / noisy.quantum();
  EXPECT_NEAR(stats[1], std_codes, 0.05 * std_codes);
  p.value_at_full = p.value_at_zero;
  EXPECT_THROW(PotentiometerAdc{p}, std::invalid_argument);
}

TEST(GaussianNoiseTest, StandardNormalStatistics) {
  GaussianNoise rng{3};
  const auto stats = statistics(100000, [&] { return rng.standard_normal(); });
  EXPECT_NEAR(stats[0], 0.0, 0.02);
  EXPECT_NEAR(stats[1], 1.0, 0.05);
  GaussianNoise a{9}, b{9};
  EXPECT_EQ(a.standard_normal(), b.standard_normal());  // seeded: reproducible
}

TEST(BacklashTest, NoTorqueInsideThePlaySpringOutside) {
  const BacklashParams p{0.02, 1000.0, 0.5};
  EXPECT_EQ(backlash_torque_Nm(p, 0.0099, 3.0), 0.0);
  EXPECT_EQ(backlash_torque_Nm(p, -0.0099, 3.0), 0.0);
  EXPECT_NEAR(backlash_torque_Nm(p, 0.011, 0.0), 1000.0 * 0.001, 1e-12);
  EXPECT_NEAR(backlash_torque_Nm(p, -0.011, -2.0), -1000.0 * 0.001 - 1.0, 1e-12);
  EXPECT_NEAR(backlash_energy_J(p, 0.012), 0.5 * 1000.0 * 0.002 * 0.002, 1e-15);
}

}  // namespace
}  // namespace hil::plant
