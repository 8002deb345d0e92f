#include "hil/plant/rwp_config.hpp"

#include <array>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <toml++/toml.h>

#include "config_text.hpp"

namespace hil::plant {
namespace {

using config_text::format_number;
using config_text::Range;

enum class ValueKind { kNumber, kInteger, kBoolean, kZeroDutyMode };

// One accepted key: where it lives, what it accepts, and which RwpParams field it fills. The same
// table drives loading, validation of programmatically built params, and rwp_config_keys().
struct KeySpec {
  std::string_view section;
  std::string_view key;
  ValueKind kind;
  bool required;
  Range range;  // kNumber / kInteger only
  double* (*number)(RwpParams&) = nullptr;
  std::int32_t* (*integer)(RwpParams&) = nullptr;
  bool* (*boolean)(RwpParams&) = nullptr;
};

constexpr KeySpec number_key(std::string_view section, std::string_view key, bool required,
                             Range range, double* (*field)(RwpParams&)) {
  return KeySpec{section, key, ValueKind::kNumber, required, range, field, nullptr, nullptr};
}
constexpr KeySpec integer_key(std::string_view section, std::string_view key, Range range,
                              std::int32_t* (*field)(RwpParams&)) {
  return KeySpec{section, key, ValueKind::kInteger, false, range, nullptr, field, nullptr};
}
constexpr KeySpec boolean_key(std::string_view section, std::string_view key,
                              bool* (*field)(RwpParams&)) {
  return KeySpec{section, key, ValueKind::kBoolean, false, Range{}, nullptr, nullptr, field};
}
constexpr KeySpec zero_mode_key(std::string_view section, std::string_view key) {
  return KeySpec{section, key, ValueKind::kZeroDutyMode, false, Range{}, nullptr, nullptr, nullptr};
}

constexpr bool kRequired = true;
constexpr bool kOptional = false;

// Ranges are sanity bounds: wide enough for any bench-top plant, narrow enough to catch unit
// mistakes (grams for kilograms, rpm for rad/s) and sign errors.
const std::array kKeys = {
    number_key("pendulum", "mass_kg", kRequired, Range::closed(0, 100),
               [](RwpParams& p) { return &p.pendulum_mass_kg; }),
    number_key("pendulum", "inertia_kgm2", kRequired, Range::left_open(0, 100),
               [](RwpParams& p) { return &p.pendulum_inertia_kgm2; }),
    number_key("pendulum", "com_distance_m", kRequired, Range::closed(0, 10),
               [](RwpParams& p) { return &p.com_distance_m; }),
    number_key("pendulum", "pivot_friction_Nms", kRequired, Range::closed(0, 100),
               [](RwpParams& p) { return &p.pivot_friction_Nms; }),
    number_key("wheel", "mass_kg", kRequired, Range::closed(0, 100),
               [](RwpParams& p) { return &p.wheel_mass_kg; }),
    number_key("wheel", "inertia_kgm2", kRequired, Range::left_open(0, 100),
               [](RwpParams& p) { return &p.wheel_inertia_kgm2; }),
    number_key("motor", "mass_kg", kRequired, Range::closed(0, 100),
               [](RwpParams& p) { return &p.motor_mass_kg; }),
    number_key("motor", "armature_resistance_ohm", kRequired, Range::left_open(0, 1e4),
               [](RwpParams& p) { return &p.armature_resistance_ohm; }),
    number_key("motor", "back_emf_V_s", kRequired, Range::closed(0, 10),
               [](RwpParams& p) { return &p.back_emf_V_s; }),
    number_key("motor", "torque_constant_Nm_A", kRequired, Range::closed(0, 10),
               [](RwpParams& p) { return &p.torque_constant_Nm_A; }),
    number_key("motor", "gear_ratio", kRequired, Range::left_open(0, 1000),
               [](RwpParams& p) { return &p.gear_ratio; }),
    number_key("motor", "friction_Nms", kRequired, Range::closed(0, 100),
               [](RwpParams& p) { return &p.motor_friction_Nms; }),
    boolean_key("motor", "speed_relative_to_body",
                [](RwpParams& p) { return &p.motor_speed_relative; }),
    number_key("environment", "gravity_m_s2", kOptional, Range::closed(0, 100),
               [](RwpParams& p) { return &p.gravity_m_s2; }),
    number_key("hbridge", "supply_V", kOptional, Range::left_open(0, 1000),
               [](RwpParams& p) { return &p.hbridge.supply_V; }),
    number_key("hbridge", "max_duty", kOptional, Range::left_open(0, 1),
               [](RwpParams& p) { return &p.hbridge.max_duty; }),
    zero_mode_key("hbridge", "zero_duty_mode"),
    integer_key("encoders", "pendulum_counts_per_rev", Range::closed(1, 16777216),
                [](RwpParams& p) { return &p.pendulum_encoder.counts_per_rev; }),
    integer_key("encoders", "motor_counts_per_rev", Range::closed(1, 16777216),
                [](RwpParams& p) { return &p.motor_encoder.counts_per_rev; }),
    number_key("simulation", "rate_hz", kOptional, Range::closed(100, 1e6),
               [](RwpParams& p) { return &p.rate_hz; }),
    number_key("initial", "theta_rad", kOptional, Range::closed(-10, 10),
               [](RwpParams& p) { return &p.initial_state[0]; }),
    number_key("initial", "theta_dot_rad_s", kOptional, Range::closed(-100, 100),
               [](RwpParams& p) { return &p.initial_state[1]; }),
    number_key("initial", "wheel_angle_rad", kOptional, Range::closed(-1e6, 1e6),
               [](RwpParams& p) { return &p.initial_state[2]; }),
    number_key("initial", "wheel_speed_rad_s", kOptional, Range::closed(-1e4, 1e4),
               [](RwpParams& p) { return &p.initial_state[3]; }),
};

// A free-text top-level key, so presets can say what they are.
constexpr std::string_view kDescriptionKey = "description";
constexpr std::string_view kZeroModeAllowed = "\"brake\" | \"coast\"";
constexpr std::string_view kBooleanAllowed = "true | false";

std::string key_path(const KeySpec& spec) {
  return std::string(spec.section) + "." + std::string(spec.key);
}

std::string allowed_text(const KeySpec& spec) {
  switch (spec.kind) {
    case ValueKind::kNumber:
    case ValueKind::kInteger:
      return spec.range.text();
    case ValueKind::kBoolean:
      return std::string(kBooleanAllowed);
    case ValueKind::kZeroDutyMode:
      return std::string(kZeroModeAllowed);
  }
  return {};
}

// What a key expects, for "wrong type" messages.
std::string expected_text(const KeySpec& spec) {
  switch (spec.kind) {
    case ValueKind::kNumber:
      return "number in " + spec.range.text();
    case ValueKind::kInteger:
      return "integer in " + spec.range.text();
    case ValueKind::kBoolean:
      return "boolean " + std::string(kBooleanAllowed);
    case ValueKind::kZeroDutyMode:
      return "string " + std::string(kZeroModeAllowed);
  }
  return {};
}

std::string_view type_name(toml::node_type type) {
  switch (type) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
    case toml::node_type::none:
      break;
  }
  return "none";
}

// The value as the user wrote it (near enough), for messages.
std::string value_text(const toml::node& node) {
  if (const auto* v = node.as_integer()) return std::to_string(v->get());
  if (const auto* v = node.as_floating_point()) {
    // Keep floats recognisable as floats ("8192.0" where an integer is expected).
    std::string text = format_number(v->get());
    if (text.find_first_of(".en") == std::string::npos) text += ".0";
    return text;
  }
  if (const auto* v = node.as_boolean()) return v->get() ? "true" : "false";
  if (const auto* v = node.as_string()) return "\"" + v->get() + "\"";
  return "<" + std::string(type_name(node.type())) + ">";
}

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& text) {
  throw ConfigError(file, key, file + ": " + text);
}

[[noreturn]] void fail_value(const std::string& file, const KeySpec& spec, const toml::node& node,
                             const std::string& problem, const std::string& allowed) {
  const std::string path = key_path(spec);
  fail(file, path, path + " = " + value_text(node) + ": " + problem + "; allowed " + allowed);
}

[[noreturn]] void fail_wrong_type(const std::string& file, const KeySpec& spec,
                                  const toml::node& node) {
  fail_value(file, spec, node, "wrong type (" + std::string(type_name(node.type())) + ")",
             expected_text(spec));
}

void apply(const std::string& file, const KeySpec& spec, const toml::node& node, RwpParams& p) {
  switch (spec.kind) {
    case ValueKind::kNumber: {
      double value = 0.0;
      if (const auto* i = node.as_integer()) {
        value = static_cast<double>(i->get());
      } else if (const auto* f = node.as_floating_point()) {
        value = f->get();
      } else {
        fail_wrong_type(file, spec, node);
      }
      if (!spec.range.contains(value)) {
        fail_value(file, spec, node, "out of range", spec.range.text());
      }
      *spec.number(p) = value;
      return;
    }
    case ValueKind::kInteger: {
      const auto* i = node.as_integer();
      if (i == nullptr) fail_wrong_type(file, spec, node);
      if (!spec.range.contains(static_cast<double>(i->get()))) {
        fail_value(file, spec, node, "out of range", spec.range.text());
      }
      *spec.integer(p) = static_cast<std::int32_t>(i->get());
      return;
    }
    case ValueKind::kBoolean: {
      const auto* b = node.as_boolean();
      if (b == nullptr) fail_wrong_type(file, spec, node);
      *spec.boolean(p) = b->get();
      return;
    }
    case ValueKind::kZeroDutyMode: {
      const auto* s = node.as_string();
      if (s == nullptr) fail_wrong_type(file, spec, node);
      if (s->get() == "brake") {
        p.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kBrake;
      } else if (s->get() == "coast") {
        p.hbridge.zero_mode = HBridgeParams::ZeroDutyMode::kCoast;
      } else {
        fail_value(file, spec, node, "unknown value", std::string(kZeroModeAllowed));
      }
      return;
    }
  }
}

std::vector<std::string_view> section_names() {
  std::vector<std::string_view> names;
  for (const auto& spec : kKeys) {
    if (names.empty() || names.back() != spec.section) names.push_back(spec.section);
  }
  return names;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string read_file(const std::string& file) {
  std::error_code ec;
  const std::filesystem::path path(file);
  if (!std::filesystem::exists(path, ec)) {
    fail(file, "", "cannot open file: does not exist; allowed a readable TOML file");
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    fail(file, "", "cannot open file: not a regular file; allowed a readable TOML file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(file, "", "cannot open file: not readable; allowed a readable TOML file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Rejects anything in the document that no KeySpec (or the description) accepts.
void reject_unknown_keys(const std::string& file, const toml::table& root) {
  const auto sections = section_names();
  for (const auto& [key, node] : root) {
    const std::string_view name = key.str();
    if (name == kDescriptionKey) {
      if (!node.is_string()) {
        fail(file, std::string(name),
             std::string(name) + " = " + value_text(node) + ": wrong type (" +
                 std::string(type_name(node.type())) + "); allowed string");
      }
      continue;
    }
    bool known = false;
    for (const auto s : sections) known = known || s == name;
    if (!known) {
      std::vector<std::string> allowed;
      for (const auto s : sections) allowed.push_back("[" + std::string(s) + "]");
      allowed.push_back(std::string(kDescriptionKey));
      fail(file, std::string(name),
           std::string(name) + ": unknown section; allowed " + join(allowed));
    }
    const auto* table = node.as_table();
    if (table == nullptr) {
      fail(file, std::string(name),
           std::string(name) + " = " + value_text(node) + ": wrong type (" +
               std::string(type_name(node.type())) + "); allowed table [" + std::string(name) +
               "]");
    }
    for (const auto& [sub_key, sub_node] : *table) {
      bool accepted = false;
      std::vector<std::string> allowed;
      for (const auto& spec : kKeys) {
        if (spec.section != name) continue;
        allowed.emplace_back(spec.key);
        accepted = accepted || spec.key == sub_key.str();
      }
      if (!accepted) {
        const std::string path = std::string(name) + "." + std::string(sub_key.str());
        fail(file, path,
             path + ": unknown key; allowed keys in [" + std::string(name) + "]: " + join(allowed));
      }
    }
  }
}

}  // namespace

RwpParams load_rwp_params(const std::filesystem::path& toml_file) {
  const std::string file = toml_file.string();
  const std::string text = read_file(file);
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    fail(file, "",
         "line " + std::to_string(begin.line) + ", column " + std::to_string(begin.column) +
             ": TOML syntax error: " + std::string(e.description()));
  }
  reject_unknown_keys(file, root);

  RwpParams params;
  for (const auto& spec : kKeys) {
    const toml::node* node = nullptr;
    if (const auto* section = root[spec.section].as_table()) node = section->get(spec.key);
    if (node == nullptr) {
      if (spec.required) {
        const std::string path = key_path(spec);
        fail(file, path, path + ": missing required key; allowed " + allowed_text(spec));
      }
      continue;  // documented default (RwpParams{})
    }
    apply(file, spec, *node, params);
  }
  return params;
}

void validate_rwp_params(const RwpParams& params) {
  RwpParams copy = params;  // the field accessors take a mutable reference
  for (const auto& spec : kKeys) {
    double value = 0.0;
    if (spec.kind == ValueKind::kNumber) {
      value = *spec.number(copy);
    } else if (spec.kind == ValueKind::kInteger) {
      value = static_cast<double>(*spec.integer(copy));
    } else if (spec.kind == ValueKind::kZeroDutyMode) {
      const auto mode = copy.hbridge.zero_mode;
      if (mode != HBridgeParams::ZeroDutyMode::kBrake &&
          mode != HBridgeParams::ZeroDutyMode::kCoast) {
        throw std::invalid_argument("RwpParams: " + key_path(spec) + ": unknown value; allowed " +
                                    std::string(kZeroModeAllowed));
      }
      continue;
    } else {
      continue;
    }
    if (!spec.range.contains(value)) {
      throw std::invalid_argument("RwpParams: " + key_path(spec) + " = " + format_number(value) +
                                  ": out of range; allowed " + spec.range.text());
    }
  }
}

std::vector<ConfigKeyInfo> rwp_config_keys() {
  RwpParams defaults;
  std::vector<ConfigKeyInfo> keys;
  for (const auto& spec : kKeys) {
    ConfigKeyInfo info;
    info.path = key_path(spec);
    info.allowed = allowed_text(spec);
    info.required = spec.required;
    if (!spec.required) {
      switch (spec.kind) {
        case ValueKind::kNumber:
          info.default_value = format_number(*spec.number(defaults));
          break;
        case ValueKind::kInteger:
          info.default_value = std::to_string(*spec.integer(defaults));
          break;
        case ValueKind::kBoolean:
          info.default_value = *spec.boolean(defaults) ? "true" : "false";
          break;
        case ValueKind::kZeroDutyMode:
          info.default_value = defaults.hbridge.zero_mode == HBridgeParams::ZeroDutyMode::kCoast
                                   ? "\"coast\""
                                   : "\"brake\"";
          break;
      }
    }
    keys.push_back(std::move(info));
  }
  return keys;
}

}  // namespace hil::plant
