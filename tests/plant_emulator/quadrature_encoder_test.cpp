#include "hil/plant/quadrature_encoder.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "hil/plant/reaction_wheel_pendulum.hpp"

namespace hil::plant {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

TEST(QuadratureEncoder, QuantumIsOneCount) {
  const QuadratureEncoder enc{EncoderParams{8192}};
  EXPECT_DOUBLE_EQ(enc.quantum_rad(), kTwoPi / 8192.0);
  EXPECT_EQ(enc.counts(0.0), 0);
  EXPECT_EQ(enc.counts(kTwoPi + 0.5 * enc.quantum_rad()), 8192);
  EXPECT_EQ(enc.counts(-0.5 * enc.quantum_rad()), -1);  // floor, not truncation
}

TEST(QuadratureEncoder, CountsAreTheFloorOfAngleOverQuantum) {
  const QuadratureEncoder enc{EncoderParams{2048}};
  const double q = enc.quantum_rad();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> angle(-1000.0, 1000.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = angle(rng);
    const int32_t c = enc.counts(a);
    // The reported angle is an exact multiple of the quantum and within one quantum below.
    EXPECT_EQ(enc.angle_rad(c), static_cast<double>(c) * q);
    EXPECT_LE(enc.angle_rad(c), a + 1e-12);
    EXPECT_GT(enc.angle_rad(c) + q, a - 1e-12);
  }
  // Mid-quantum angles land exactly on their count.
  for (int32_t k = -5000; k <= 5000; k += 7) {
    EXPECT_EQ(enc.counts((k + 0.5) * q), k);
  }
}

TEST(QuadratureEncoder, WrapsLikeAnInt32Register) {
  const QuadratureEncoder enc{EncoderParams{8192}};
  const double q = enc.quantum_rad();
  constexpr double kTwoPow31 = 2147483648.0;
  EXPECT_EQ(enc.counts((kTwoPow31 - 0.5) * q), std::numeric_limits<int32_t>::max());
  EXPECT_EQ(enc.counts((kTwoPow31 + 0.5) * q), std::numeric_limits<int32_t>::min());
  EXPECT_EQ(enc.counts((kTwoPow31 + 10.5) * q), std::numeric_limits<int32_t>::min() + 10);
  EXPECT_EQ(enc.counts((-kTwoPow31 + 0.5) * q), std::numeric_limits<int32_t>::min());
  EXPECT_EQ(enc.counts((-kTwoPow31 - 0.5) * q), std::numeric_limits<int32_t>::max());
  // A full 2^32 counts later the register reads the same.
  EXPECT_EQ(enc.counts((4294967296.0 + 123.5) * q), 123);
  EXPECT_EQ(enc.counts((-4294967296.0 - 123.5) * q), -124);
}

TEST(QuadratureEncoder, DifferencesAcrossTheWrapAreCorrect) {
  // The DUT computes deltas of consecutive readings in uint32 arithmetic; they must stay right.
  const QuadratureEncoder enc{EncoderParams{2048}};
  const double q = enc.quantum_rad();
  const double start = (2147483648.0 - 3.5) * q;
  const auto before = static_cast<uint32_t>(enc.counts(start));
  const auto after = static_cast<uint32_t>(enc.counts(start + 7.0 * q));
  EXPECT_EQ(static_cast<int32_t>(after - before), 7);
}

TEST(QuadratureEncoder, HugeAndNonFiniteAnglesAreSafe) {
  const QuadratureEncoder enc{EncoderParams{8192}};
  EXPECT_EQ(enc.counts(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(enc.counts(std::numeric_limits<double>::infinity()), 0);
  // Beyond int64 range: defined (multiple of 2^32 counts at this magnitude -> some value).
  const int32_t c = enc.counts(1e30);
  EXPECT_EQ(c, enc.counts(1e30));
}

TEST(QuadratureEncoder, RejectsNonPositiveResolution) {
  EXPECT_THROW(QuadratureEncoder(EncoderParams{0}), std::invalid_argument);
  EXPECT_THROW(QuadratureEncoder(EncoderParams{-4}), std::invalid_argument);
}

TEST(RwpSensors, PendulumEncoderReadsThetaZeroAtUpright) {
  ReactionWheelPendulum plant{RwpParams{}};
  std::array<int32_t, 2> counts{-7, -7};
  plant.reset(std::array<double, 4>{0.0, 0.0, 0.0, 0.0});
  plant.read_sensors(counts);
  EXPECT_EQ(counts[0], 0);
  EXPECT_EQ(counts[1], 0);

  const double q = kTwoPi / 8192.0;
  plant.reset(std::array<double, 4>{-100.5 * q, 0.0, -100.5 * q, 0.0});
  plant.read_sensors(counts);
  EXPECT_EQ(counts[0], -101);
  EXPECT_EQ(counts[1], 0);  // wheel turning with the body: the motor shaft has not moved
}

TEST(RwpSensors, MotorEncoderMeasuresGearRatioTimesWheelMinusBody) {
  const RwpParams params;
  ReactionWheelPendulum plant{params};
  const QuadratureEncoder motor{EncoderParams{2048}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-50.0, 50.0);
  std::array<int32_t, 2> counts{};
  for (int i = 0; i < 1000; ++i) {
    const double theta = angle(rng) / 50.0;
    const double wheel = angle(rng);
    plant.reset(std::array<double, 4>{theta, 0.0, wheel, 0.0});
    plant.read_sensors(counts);
    EXPECT_EQ(counts[1], motor.counts(params.gear_ratio * (wheel - theta)));
    EXPECT_EQ(counts[0], QuadratureEncoder(EncoderParams{8192}).counts(theta));
  }
  // One wheel revolution relative to the body is n motor revolutions.
  plant.reset(std::array<double, 4>{0.25, 0.0, 0.25 + kTwoPi + 1e-9, 0.0});
  plant.read_sensors(counts);
  EXPECT_EQ(counts[1], 14 * 2048);
}

TEST(RwpSensors, ShortSpanIsFilledPartially) {
  ReactionWheelPendulum plant{RwpParams{}};
  plant.reset(std::array<double, 4>{0.5, 0.0, 3.0, 0.0});
  std::array<int32_t, 1> one{-1};
  plant.read_sensors(one);
  EXPECT_EQ(one[0], QuadratureEncoder(EncoderParams{8192}).counts(0.5));
}

}  // namespace
}  // namespace hil::plant
