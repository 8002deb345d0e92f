#include "hil/plant/two_wheeled_robot_config.hpp"

#include <array>
#include <stdexcept>
#include <string_view>

#include "config_schema.hpp"

namespace hil::plant {
namespace {

using config_schema::boolean_key;
using config_schema::choice_key;
using config_schema::integer_key;
using config_schema::kOptional;
using config_schema::number_key;
using config_text::Range;
using P = TwoWheeledRobotParams;
using Key = config_schema::KeySpec<P>;

constexpr std::array<std::string_view, 2> kZeroModes = {"brake", "coast"};
constexpr std::array<std::string_view, 3> kDecodings = {"x1", "x2", "x4"};

const std::array kKeys = {
    number_key<P>("body", "mass_kg", kOptional, Range::left_open(0, 100),
                  [](P& p) { return &p.body_mass_kg; }),
    number_key<P>("body", "inertia_kgm2", kOptional, Range::left_open(0, 100),
                  [](P& p) { return &p.body_inertia_kgm2; }),
    number_key<P>("body", "com_height_m", kOptional, Range::closed(0, 10),
                  [](P& p) { return &p.com_height_m; }),
    number_key<P>("body", "yaw_inertia_kgm2", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.body_yaw_inertia_kgm2; }),
    number_key<P>("body", "roll_inertia_kgm2", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.body_roll_inertia_kgm2; }),
    number_key<P>("wheel", "mass_kg", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.wheel_mass_kg; }),
    number_key<P>("wheel", "inertia_kgm2", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.wheel_inertia_kgm2; }),
    number_key<P>("wheel", "radius_m", kOptional, Range::left_open(0, 10),
                  [](P& p) { return &p.wheel_radius_m; }),
    number_key<P>("wheel", "track_width_m", kOptional, Range::left_open(0, 10),
                  [](P& p) { return &p.track_width_m; }),
    boolean_key<P>("wheel", "both_wheels_inertia", [](P& p) { return &p.both_wheels_inertia; }),
    number_key<P>("motor", "resistance_ohm", kOptional, Range::left_open(0, 1e4),
                  [](P& p) { return &p.motor.resistance_ohm; }),
    number_key<P>("motor", "inductance_H", kOptional, Range::closed(0, 10),
                  [](P& p) { return &p.motor.inductance_H; }),
    number_key<P>("motor", "torque_constant_Nm_A", kOptional, Range::closed(0, 10),
                  [](P& p) { return &p.motor.torque_constant_Nm_A; }),
    number_key<P>("motor", "back_emf_V_s", kOptional, Range::closed(0, 10),
                  [](P& p) { return &p.motor.back_emf_V_s; }),
    number_key<P>("motor", "gear_ratio", kOptional, Range::left_open(0, 1000),
                  [](P& p) { return &p.motor.gear_ratio; }),
    number_key<P>("motor", "viscous_friction_Nms", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.motor.viscous_friction_Nms; }),
    number_key<P>("motor", "coulomb_friction_Nm", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.motor.coulomb_friction_Nm; }),
    boolean_key<P>("motor", "speed_relative_to_body", [](P& p) { return &p.motor_speed_relative; }),
    number_key<P>("battery", "voltage_V", kOptional, Range::left_open(0, 100),
                  [](P& p) { return &p.hbridge.supply_V; }),
    number_key<P>("hbridge", "max_duty", kOptional, Range::left_open(0, 1),
                  [](P& p) { return &p.hbridge.max_duty; }),
    choice_key<P>(
        "hbridge", "zero_duty_mode", kZeroModes,
        [](const P& p) { return static_cast<int>(p.hbridge.zero_mode); },
        [](P& p, int c) { p.hbridge.zero_mode = static_cast<HBridgeParams::ZeroDutyMode>(c); }),
    number_key<P>("hbridge", "dead_zone_duty", kOptional, Range{0, 1, false, true},
                  [](P& p) { return &p.hbridge.dead_zone_duty; }),
    number_key<P>("hbridge", "dead_time_s", kOptional, Range::closed(0, 1e-3),
                  [](P& p) { return &p.hbridge.dead_time_s; }),
    number_key<P>("hbridge", "pwm_frequency_hz", kOptional, Range::left_open(0, 1e7),
                  [](P& p) { return &p.hbridge.pwm_frequency_hz; }),
    number_key<P>("environment", "gravity_m_s2", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.gravity_m_s2; }),
    integer_key<P>("encoders", "wheel_counts_per_rev", Range::closed(1, 16777216),
                   [](P& p) { return &p.wheel_encoder.counts_per_rev; }),
    choice_key<P>(
        "encoders", "decoding", kDecodings,
        [](const P& p) { return static_cast<int>(p.wheel_encoder.decoding); },
        [](P& p, int c) { p.wheel_encoder.decoding = static_cast<EncoderDecoding>(c); }),
    number_key<P>("imu", "accel_full_scale_g", kOptional, Range::closed(2, 16),
                  [](P& p) { return &p.imu.accel_full_scale_g; }),
    number_key<P>("imu", "gyro_full_scale_dps", kOptional, Range::closed(250, 2000),
                  [](P& p) { return &p.imu.gyro_full_scale_dps; }),
    number_key<P>("imu", "accel_noise_density_g_rtHz", kOptional, Range::closed(0, 1),
                  [](P& p) { return &p.imu.accel_noise_density_g_rtHz; }),
    number_key<P>("imu", "gyro_noise_density_dps_rtHz", kOptional, Range::closed(0, 10),
                  [](P& p) { return &p.imu.gyro_noise_density_dps_rtHz; }),
    number_key<P>("imu", "accel_bias_x_g", kOptional, Range::closed(-16, 16),
                  [](P& p) { return &p.imu.accel_bias_g[0]; }),
    number_key<P>("imu", "accel_bias_z_g", kOptional, Range::closed(-16, 16),
                  [](P& p) { return &p.imu.accel_bias_g[2]; }),
    number_key<P>("imu", "gyro_bias_y_dps", kOptional, Range::closed(-2000, 2000),
                  [](P& p) { return &p.imu.gyro_bias_dps[1]; }),
    number_key<P>("imu", "sample_rate_hz", kOptional, Range::left_open(0, 1e5),
                  [](P& p) { return &p.imu.sample_rate_hz; }),
    number_key<P>("imu", "noise_bandwidth_hz", kOptional, Range::closed(0, 1e5),
                  [](P& p) { return &p.imu.noise_bandwidth_hz; }),
    number_key<P>("imu", "distance_m", kOptional, Range::closed(0, 10),
                  [](P& p) { return &p.imu_distance_m; }),
    integer_key<P>("battery_sensor", "bits", Range::closed(1, 24),
                   [](P& p) { return &p.battery_adc.bits; }),
    number_key<P>("battery_sensor", "volts_at_full_V", kOptional, Range::left_open(0, 100),
                  [](P& p) { return &p.battery_adc.value_at_full; }),
    number_key<P>("battery_sensor", "noise_std_V", kOptional, Range::closed(0, 10),
                  [](P& p) { return &p.battery_adc.noise_std; }),
    number_key<P>("simulation", "rate_hz", kOptional, Range::closed(100, 1e6),
                  [](P& p) { return &p.rate_hz; }),
    number_key<P>("initial", "theta_rad", kOptional, Range::closed(-1e6, 1e6),
                  [](P& p) { return &p.initial_state[0]; }),
    number_key<P>("initial", "psi_rad", kOptional, Range::closed(-3.2, 3.2),
                  [](P& p) { return &p.initial_state[1]; }),
    number_key<P>("initial", "theta_dot_rad_s", kOptional, Range::closed(-1e4, 1e4),
                  [](P& p) { return &p.initial_state[2]; }),
    number_key<P>("initial", "psi_dot_rad_s", kOptional, Range::closed(-100, 100),
                  [](P& p) { return &p.initial_state[3]; }),
    number_key<P>("initial", "yaw_rad", kOptional, Range::closed(-1e6, 1e6),
                  [](P& p) { return &p.initial_state[4]; }),
    number_key<P>("initial", "yaw_rate_rad_s", kOptional, Range::closed(-100, 100),
                  [](P& p) { return &p.initial_state[5]; }),
};

std::span<const Key> keys() {
  return kKeys;
}

std::string cross_check(const P& p) {
  using config_text::format_number;
  const double fs = p.imu.accel_full_scale_g;
  if (fs != 2 && fs != 4 && fs != 8 && fs != 16) {
    return "imu.accel_full_scale_g = " + format_number(fs) +
           ": not a full-scale setting; allowed 2 | 4 | 8 | 16";
  }
  const double gs = p.imu.gyro_full_scale_dps;
  if (gs != 250 && gs != 500 && gs != 1000 && gs != 2000) {
    return "imu.gyro_full_scale_dps = " + format_number(gs) +
           ": not a full-scale setting; allowed 250 | 500 | 1000 | 2000";
  }
  const int divisor = p.wheel_encoder.decoding == EncoderDecoding::kX1   ? 4
                      : p.wheel_encoder.decoding == EncoderDecoding::kX2 ? 2
                                                                         : 1;
  if (p.wheel_encoder.counts_per_rev % divisor != 0) {
    return "encoders.wheel_counts_per_rev = " + std::to_string(p.wheel_encoder.counts_per_rev) +
           ": not divisible by " + std::to_string(divisor) +
           " for this decoding; allowed a multiple of 4 (x1) or 2 (x2)";
  }
  if (std::string h = config_schema::hbridge_problem(p.hbridge); !h.empty()) return h;
  if (p.body_inertia_kgm2 *
          ((p.body_mass_kg + 2 * p.wheel_mass_kg) * p.wheel_radius_m * p.wheel_radius_m) <=
      0.0) {
    return "body.inertia_kgm2 = " + format_number(p.body_inertia_kgm2) +
           ": the mass matrix is singular; allowed > 0 with a positive mass";
  }
  // The yaw inertia Y0 + k sin^2(psi) (two_wheeled_robot.hpp) must stay positive at every pitch:
  // its two extremes are upright (wheels + I_z) and lying flat (wheels + I_x + m_p L^2).
  const double upright = robot_yaw_inertia_upright_kgm2(p);
  if (!(upright > 0.0) || !(upright + robot_yaw_inertia_tilt_kgm2(p) > 0.0)) {
    return "body.yaw_inertia_kgm2 = " + format_number(p.body_yaw_inertia_kgm2) +
           ": the yaw inertia is zero (no wheel mass or inertia, no body inertia); allowed > 0 "
           "when wheel.mass_kg and wheel.inertia_kgm2 are 0";
  }
  return {};
}

}  // namespace

TwoWheeledRobotParams load_two_wheeled_robot_params(const std::filesystem::path& toml_file) {
  return config_schema::load_checked<P>(toml_file, keys(), cross_check);
}

void validate_two_wheeled_robot_params(const TwoWheeledRobotParams& params) {
  config_schema::validate_checked<P>("TwoWheeledRobotParams", params, keys(), cross_check);
}

std::vector<ConfigKeyInfo> two_wheeled_robot_config_keys() {
  return config_schema::key_infos(keys(), P{});
}

}  // namespace hil::plant
