#include "hil/plant/rwp_config.hpp"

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
using config_schema::kRequired;
using config_schema::number_key;
using config_text::Range;
using Key = config_schema::KeySpec<RwpParams>;

constexpr std::array<std::string_view, 2> kZeroModes = {"brake", "coast"};

// Ranges are sanity bounds: wide enough for any bench-top plant, narrow enough to catch unit
// mistakes (grams for kilograms, rpm for rad/s) and sign errors.
const std::array kKeys = {
    number_key<RwpParams>("pendulum", "mass_kg", kRequired, Range::closed(0, 100),
                          [](RwpParams& p) { return &p.pendulum_mass_kg; }),
    number_key<RwpParams>("pendulum", "inertia_kgm2", kRequired, Range::left_open(0, 100),
                          [](RwpParams& p) { return &p.pendulum_inertia_kgm2; }),
    number_key<RwpParams>("pendulum", "com_distance_m", kRequired, Range::closed(0, 10),
                          [](RwpParams& p) { return &p.com_distance_m; }),
    number_key<RwpParams>("pendulum", "pivot_friction_Nms", kRequired, Range::closed(0, 100),
                          [](RwpParams& p) { return &p.pivot_friction_Nms; }),
    number_key<RwpParams>("wheel", "mass_kg", kRequired, Range::closed(0, 100),
                          [](RwpParams& p) { return &p.wheel_mass_kg; }),
    number_key<RwpParams>("wheel", "inertia_kgm2", kRequired, Range::left_open(0, 100),
                          [](RwpParams& p) { return &p.wheel_inertia_kgm2; }),
    number_key<RwpParams>("motor", "mass_kg", kRequired, Range::closed(0, 100),
                          [](RwpParams& p) { return &p.motor_mass_kg; }),
    number_key<RwpParams>("motor", "armature_resistance_ohm", kRequired, Range::left_open(0, 1e4),
                          [](RwpParams& p) { return &p.armature_resistance_ohm; }),
    number_key<RwpParams>("motor", "back_emf_V_s", kRequired, Range::closed(0, 10),
                          [](RwpParams& p) { return &p.back_emf_V_s; }),
    number_key<RwpParams>("motor", "torque_constant_Nm_A", kRequired, Range::closed(0, 10),
                          [](RwpParams& p) { return &p.torque_constant_Nm_A; }),
    number_key<RwpParams>("motor", "gear_ratio", kRequired, Range::left_open(0, 1000),
                          [](RwpParams& p) { return &p.gear_ratio; }),
    number_key<RwpParams>("motor", "friction_Nms", kRequired, Range::closed(0, 100),
                          [](RwpParams& p) { return &p.motor_friction_Nms; }),
    boolean_key<RwpParams>("motor", "speed_relative_to_body",
                           [](RwpParams& p) { return &p.motor_speed_relative; }),
    number_key<RwpParams>("backlash", "dead_band_rad", kOptional, Range::closed(0, 1),
                          [](RwpParams& p) { return &p.backlash.dead_band_rad; }),
    number_key<RwpParams>("backlash", "contact_stiffness_Nm_rad", kOptional,
                          Range::left_open(0, 1e7),
                          [](RwpParams& p) { return &p.backlash.contact_stiffness_Nm_rad; }),
    number_key<RwpParams>("backlash", "contact_damping_Nms", kOptional, Range::closed(0, 1e3),
                          [](RwpParams& p) { return &p.backlash.contact_damping_Nms; }),
    number_key<RwpParams>("backlash", "motor_side_inertia_kgm2", kOptional, Range::closed(0, 100),
                          [](RwpParams& p) { return &p.motor_side_inertia_kgm2; }),
    number_key<RwpParams>("environment", "gravity_m_s2", kOptional, Range::closed(0, 100),
                          [](RwpParams& p) { return &p.gravity_m_s2; }),
    number_key<RwpParams>("hbridge", "supply_V", kOptional, Range::left_open(0, 1000),
                          [](RwpParams& p) { return &p.hbridge.supply_V; }),
    number_key<RwpParams>("hbridge", "max_duty", kOptional, Range::left_open(0, 1),
                          [](RwpParams& p) { return &p.hbridge.max_duty; }),
    choice_key<RwpParams>(
        "hbridge", "zero_duty_mode", kZeroModes,
        [](const RwpParams& p) { return static_cast<int>(p.hbridge.zero_mode); },
        [](RwpParams& p, int c) {
          p.hbridge.zero_mode = static_cast<HBridgeParams::ZeroDutyMode>(c);
        }),
    number_key<RwpParams>("hbridge", "dead_zone_duty", kOptional, Range{0, 1, false, true},
                          [](RwpParams& p) { return &p.hbridge.dead_zone_duty; }),
    number_key<RwpParams>("hbridge", "dead_time_s", kOptional, Range::closed(0, 1e-3),
                          [](RwpParams& p) { return &p.hbridge.dead_time_s; }),
    number_key<RwpParams>("hbridge", "pwm_frequency_hz", kOptional, Range::left_open(0, 1e7),
                          [](RwpParams& p) { return &p.hbridge.pwm_frequency_hz; }),
    integer_key<RwpParams>("encoders", "pendulum_counts_per_rev", Range::closed(1, 16777216),
                           [](RwpParams& p) { return &p.pendulum_encoder.counts_per_rev; }),
    integer_key<RwpParams>("encoders", "motor_counts_per_rev", Range::closed(1, 16777216),
                           [](RwpParams& p) { return &p.motor_encoder.counts_per_rev; }),
    number_key<RwpParams>("simulation", "rate_hz", kOptional, Range::closed(100, 1e6),
                          [](RwpParams& p) { return &p.rate_hz; }),
    number_key<RwpParams>("initial", "theta_rad", kOptional, Range::closed(-10, 10),
                          [](RwpParams& p) { return &p.initial_state[0]; }),
    number_key<RwpParams>("initial", "theta_dot_rad_s", kOptional, Range::closed(-100, 100),
                          [](RwpParams& p) { return &p.initial_state[1]; }),
    number_key<RwpParams>("initial", "wheel_angle_rad", kOptional, Range::closed(-1e6, 1e6),
                          [](RwpParams& p) { return &p.initial_state[2]; }),
    number_key<RwpParams>("initial", "wheel_speed_rad_s", kOptional, Range::closed(-1e4, 1e4),
                          [](RwpParams& p) { return &p.initial_state[3]; }),
};

std::span<const Key> keys() {
  return kKeys;
}

std::string cross_check(const RwpParams& p) {
  if (p.backlash.dead_band_rad > 0.0 && !(p.motor_side_inertia_kgm2 > 0.0)) {
    return "backlash.motor_side_inertia_kgm2 = " +
           config_text::format_number(p.motor_side_inertia_kgm2) +
           ": must be > 0 when backlash.dead_band_rad > 0; allowed (0, 100]";
  }
  // The H-bridge would throw on it later, naming neither file nor key (issue 15).
  return config_schema::hbridge_problem(p.hbridge);
}

}  // namespace

RwpParams load_rwp_params(const std::filesystem::path& toml_file) {
  return config_schema::load_checked<RwpParams>(toml_file, keys(), cross_check);
}

void validate_rwp_params(const RwpParams& params) {
  config_schema::validate_checked<RwpParams>("RwpParams", params, keys(), cross_check);
}

std::vector<ConfigKeyInfo> rwp_config_keys() {
  return config_schema::key_infos(keys(), RwpParams{});
}

}  // namespace hil::plant
