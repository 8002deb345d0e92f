#include "hil/plant/cart_pendulum_config.hpp"

#include <array>
#include <stdexcept>
#include <string_view>

#include "config_schema.hpp"

namespace hil::plant {
namespace {

using config_schema::choice_key;
using config_schema::integer_key;
using config_schema::kOptional;
using config_schema::number_key;
using config_text::Range;
using P = CartPendulumParams;
using Key = config_schema::KeySpec<P>;

constexpr std::array<std::string_view, 2> kDrives = {"servo", "dc_motor"};
constexpr std::array<std::string_view, 2> kZeroModes = {"brake", "coast"};

const std::array kKeys = {
    choice_key<P>(
        "drive", "mode", kDrives, [](const P& p) { return static_cast<int>(p.drive); },
        [](P& p, int c) { p.drive = static_cast<P::Drive>(c); }),
    number_key<P>("servo", "a1_s", kOptional, Range::left_open(0, 10),
                  [](P& p) { return &p.servo_a1_s; }),
    number_key<P>("servo", "a2_s2", kOptional, Range::left_open(0, 10),
                  [](P& p) { return &p.servo_a2_s2; }),
    number_key<P>("servo", "reference_m_per_unit", kOptional, Range::left_open(0, 10),
                  [](P& p) { return &p.servo_reference_m_per_unit; }),
    number_key<P>("cart", "mass_kg", kOptional, Range::left_open(0, 100),
                  [](P& p) { return &p.cart_mass_kg; }),
    number_key<P>("cart", "friction_Ns_m", kOptional, Range::closed(0, 1000),
                  [](P& p) { return &p.cart_friction_Ns_m; }),
    number_key<P>("cart", "pulley_radius_m", kOptional, Range::left_open(0, 1),
                  [](P& p) { return &p.pulley_radius_m; }),
    number_key<P>("cart", "travel_limit_m", kOptional, Range::left_open(0, 10),
                  [](P& p) { return &p.travel_limit_m; }),
    number_key<P>("cart", "restitution", kOptional, Range::closed(0, 1),
                  [](P& p) { return &p.cart_restitution; }),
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
    number_key<P>("hbridge", "supply_V", kOptional, Range::left_open(0, 1000),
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
    number_key<P>("pendulum", "tip_mass_kg", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.tip_mass_kg; }),
    number_key<P>("pendulum", "rod_mass_kg", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.rod_mass_kg; }),
    number_key<P>("pendulum", "length_m", kOptional, Range::left_open(0, 10),
                  [](P& p) { return &p.length_m; }),
    number_key<P>("pendulum", "pivot_friction_Nms", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.pivot_friction_Nms; }),
    number_key<P>("pendulum", "angle_limit_rad", kOptional, Range::left_open(0, 1.5),
                  [](P& p) { return &p.angle_limit_rad; }),
    number_key<P>("pendulum", "restitution", kOptional, Range::closed(0, 1),
                  [](P& p) { return &p.pendulum_restitution; }),
    number_key<P>("environment", "gravity_m_s2", kOptional, Range::closed(0, 100),
                  [](P& p) { return &p.gravity_m_s2; }),
    number_key<P>("stops", "rest_speed", kOptional, Range::closed(0, 1),
                  [](P& p) { return &p.rest_speed; }),
    number_key<P>("stops", "cart_switch_zone_m", kOptional, Range::closed(0, 1),
                  [](P& p) { return &p.cart_switch_zone_m; }),
    number_key<P>("stops", "pendulum_switch_zone_rad", kOptional, Range::closed(0, 1),
                  [](P& p) { return &p.pendulum_switch_zone_rad; }),
    integer_key<P>("position_sensor", "bits", Range::closed(1, 24),
                   [](P& p) { return &p.position_adc.bits; }),
    number_key<P>("position_sensor", "value_at_zero_m", kOptional, Range::closed(-10, 10),
                  [](P& p) { return &p.position_adc.value_at_zero; }),
    number_key<P>("position_sensor", "value_at_full_m", kOptional, Range::closed(-10, 10),
                  [](P& p) { return &p.position_adc.value_at_full; }),
    number_key<P>("position_sensor", "noise_std_m", kOptional, Range::closed(0, 1),
                  [](P& p) { return &p.position_adc.noise_std; }),
    integer_key<P>("angle_sensor", "bits", Range::closed(1, 24),
                   [](P& p) { return &p.angle_adc.bits; }),
    number_key<P>("angle_sensor", "value_at_zero_rad", kOptional, Range::closed(-10, 10),
                  [](P& p) { return &p.angle_adc.value_at_zero; }),
    number_key<P>("angle_sensor", "value_at_full_rad", kOptional, Range::closed(-10, 10),
                  [](P& p) { return &p.angle_adc.value_at_full; }),
    number_key<P>("angle_sensor", "noise_std_rad", kOptional, Range::closed(0, 1),
                  [](P& p) { return &p.angle_adc.noise_std; }),
    number_key<P>("simulation", "rate_hz", kOptional, Range::closed(100, 1e6),
                  [](P& p) { return &p.rate_hz; }),
    number_key<P>("initial", "x_m", kOptional, Range::closed(-10, 10),
                  [](P& p) { return &p.initial_state[0]; }),
    number_key<P>("initial", "x_dot_m_s", kOptional, Range::closed(-100, 100),
                  [](P& p) { return &p.initial_state[1]; }),
    number_key<P>("initial", "theta_rad", kOptional, Range::closed(-1.5, 1.5),
                  [](P& p) { return &p.initial_state[2]; }),
    number_key<P>("initial", "theta_dot_rad_s", kOptional, Range::closed(-100, 100),
                  [](P& p) { return &p.initial_state[3]; }),
};

std::span<const Key> keys() {
  return kKeys;
}

// Conditions between keys; returns "" or the message tail "<key> = <value>: <problem>; allowed".
std::string cross_check(const P& p) {
  using config_text::format_number;
  if (!(p.pendulum_mass_kg() > 0.0)) {
    return "pendulum.tip_mass_kg = " + format_number(p.tip_mass_kg) +
           ": the pendulum has no mass (rod_mass_kg is 0 too); allowed tip_mass_kg + rod_mass_kg > "
           "0";
  }
  if (p.position_adc.value_at_full == p.position_adc.value_at_zero) {
    return "position_sensor.value_at_full_m = " + format_number(p.position_adc.value_at_full) +
           ": equals value_at_zero_m; allowed any other value";
  }
  if (p.angle_adc.value_at_full == p.angle_adc.value_at_zero) {
    return "angle_sensor.value_at_full_rad = " + format_number(p.angle_adc.value_at_full) +
           ": equals value_at_zero_rad; allowed any other value";
  }
  if (std::string h = config_schema::hbridge_problem(p.hbridge); !h.empty()) return h;
  for (int i : {0, 2}) {
    const double limit = i == 0 ? p.travel_limit_m : p.angle_limit_rad;
    if (std::abs(p.initial_state[static_cast<std::size_t>(i)]) > limit) {
      return std::string(i == 0 ? "initial.x_m" : "initial.theta_rad") + " = " +
             format_number(p.initial_state[static_cast<std::size_t>(i)]) +
             ": outside the stops; allowed [-" + format_number(limit) + ", " +
             format_number(limit) + "]";
    }
  }
  return {};
}

}  // namespace

CartPendulumParams load_cart_pendulum_params(const std::filesystem::path& toml_file) {
  return config_schema::load_checked<P>(toml_file, keys(), cross_check);
}

void validate_cart_pendulum_params(const CartPendulumParams& params) {
  config_schema::validate_checked<P>("CartPendulumParams", params, keys(), cross_check);
}

std::vector<ConfigKeyInfo> cart_pendulum_config_keys() {
  return config_schema::key_infos(keys(), P{});
}

}  // namespace hil::plant
