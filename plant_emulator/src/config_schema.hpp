#pragma once
// Table-driven strict TOML loading, shared by every plant's configuration (private to hil_plant).
// One KeySpec per accepted key says where it lives, what it accepts and which field of the
// parameter struct it fills; the same table drives loading, validation of programmatically built
// parameters, and the key listing the documentation test checks.
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "config_text.hpp"
#include "hil/plant/config_error.hpp"
#include "hil/plant/config_keys.hpp"
#include "hil/plant/h_bridge.hpp"
#include "hil/rt/toml_config.hpp"

namespace hil::plant::config_schema {

using config_text::format_number;
using config_text::Range;

enum class ValueKind { kNumber, kInteger, kBoolean, kChoice };

template <class P>
struct KeySpec {
  std::string_view section;
  std::string_view key;
  ValueKind kind;
  bool required;
  Range range;  // kNumber / kInteger only
  double* (*number)(P&) = nullptr;
  std::int32_t* (*integer)(P&) = nullptr;
  bool* (*boolean)(P&) = nullptr;
  // kChoice: the allowed strings; get/set map them to the index in choices.
  std::span<const std::string_view> choices{};
  int (*get_choice)(const P&) = nullptr;
  void (*set_choice)(P&, int) = nullptr;
};

constexpr bool kRequired = true;
constexpr bool kOptional = false;

template <class P>
constexpr KeySpec<P> number_key(std::string_view section, std::string_view key, bool required,
                                Range range, double* (*field)(P&)) {
  return KeySpec<P>{section, key, ValueKind::kNumber, required, range, field, nullptr, nullptr};
}
template <class P>
constexpr KeySpec<P> integer_key(std::string_view section, std::string_view key, Range range,
                                 std::int32_t* (*field)(P&)) {
  return KeySpec<P>{section, key, ValueKind::kInteger, false, range, nullptr, field, nullptr};
}
template <class P>
constexpr KeySpec<P> boolean_key(std::string_view section, std::string_view key,
                                 bool* (*field)(P&)) {
  return KeySpec<P>{section, key, ValueKind::kBoolean, false, Range{}, nullptr, nullptr, field};
}
template <class P>
constexpr KeySpec<P> choice_key(std::string_view section, std::string_view key,
                                std::span<const std::string_view> choices, int (*get)(const P&),
                                void (*set)(P&, int)) {
  return KeySpec<P>{
      section, key, ValueKind::kChoice, false, Range{}, nullptr, nullptr, nullptr, choices,
      get,     set};
}

// A free-text top-level key, so presets can say what they are.
constexpr std::string_view kDescriptionKey = "description";
constexpr std::string_view kBooleanAllowed = "true | false";

template <class P>
std::string key_path(const KeySpec<P>& spec) {
  return std::string(spec.section) + "." + std::string(spec.key);
}

template <class P>
std::string choices_text(const KeySpec<P>& spec) {
  return hil::rt::config::choices_text(spec.choices);
}

template <class P>
std::string allowed_text(const KeySpec<P>& spec) {
  switch (spec.kind) {
    case ValueKind::kNumber:
    case ValueKind::kInteger:
      return spec.range.text();
    case ValueKind::kBoolean:
      return std::string(kBooleanAllowed);
    case ValueKind::kChoice:
      return choices_text(spec);
  }
  return {};
}

// Throws ConfigError(file, key, "<file>: <text>"), for checks that span several keys.
[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& text);

template <class P>
void apply(const hil::rt::config::TomlReader& r, const KeySpec<P>& spec, P& p) {
  const std::string path = key_path(spec);
  switch (spec.kind) {
    case ValueKind::kNumber:
      if (const auto v = r.number(path, spec.range, spec.required)) *spec.number(p) = *v;
      return;
    case ValueKind::kInteger:
      if (const auto v = r.integer(path, spec.range, spec.required)) {
        *spec.integer(p) = static_cast<std::int32_t>(*v);
      }
      return;
    case ValueKind::kBoolean:
      if (const auto v = r.boolean(path, spec.required)) *spec.boolean(p) = *v;
      return;
    case ValueKind::kChoice:
      if (const auto v = r.choice(path, spec.choices, spec.required)) {
        spec.set_choice(p, static_cast<int>(*v));
      }
      return;
  }
}

// Rejects anything in the document that no KeySpec (or the description) accepts.
template <class P>
void reject_unknown_keys(const hil::rt::config::TomlReader& r, std::span<const KeySpec<P>> keys) {
  std::vector<std::vector<std::string_view>> names;
  std::vector<hil::rt::config::SectionKeys> schema;
  for (const auto& spec : keys) {
    std::size_t s = 0;
    while (s < schema.size() && schema[s].section != spec.section) ++s;
    if (s == schema.size()) {
      schema.push_back({spec.section, {}});
      names.emplace_back();
    }
    names[s].push_back(spec.key);
  }
  for (std::size_t s = 0; s < schema.size(); ++s) schema[s].keys = names[s];
  const std::string_view free_text[] = {kDescriptionKey};
  r.reject_unknown(schema, free_text);
}

// Loads file into a copy of defaults. Absent optional keys keep the defaults.
template <class P>
P load(const std::filesystem::path& toml_file, std::span<const KeySpec<P>> keys, P params) {
  const std::string file = toml_file.string();
  const toml::table root = hil::rt::config::parse_file(file);
  const hil::rt::config::TomlReader reader(file, root);
  reject_unknown_keys(reader, keys);
  for (const auto& spec : keys) apply(reader, spec, params);
  return params;
}

// Throws std::invalid_argument("<what>: <key> = <value>: out of range; allowed <range>").
template <class P>
void validate(std::string_view what, const P& params, std::span<const KeySpec<P>> keys) {
  P copy = params;  // the field accessors take a mutable reference
  for (const auto& spec : keys) {
    double value = 0.0;
    if (spec.kind == ValueKind::kNumber) {
      value = *spec.number(copy);
    } else if (spec.kind == ValueKind::kInteger) {
      value = static_cast<double>(*spec.integer(copy));
    } else if (spec.kind == ValueKind::kChoice) {
      const int c = spec.get_choice(copy);
      if (c < 0 || static_cast<std::size_t>(c) >= spec.choices.size()) {
        throw std::invalid_argument(std::string(what) + ": " + key_path(spec) +
                                    ": unknown value; allowed " + choices_text(spec));
      }
      continue;
    } else {
      continue;
    }
    if (!spec.range.contains(value)) {
      throw std::invalid_argument(std::string(what) + ": " + key_path(spec) + " = " +
                                  format_number(value) + ": out of range; allowed " +
                                  spec.range.text());
    }
  }
}

// A preset's checks across keys: "" or "<key> = <value>: <why>; allowed <what>" (the first word
// names the key, for the file's error).
template <class P>
using CrossCheck = std::string (*)(const P&);

// load() plus the cross-key check, as a ConfigError naming file and key.
template <class P>
P load_checked(const std::filesystem::path& toml_file, std::span<const KeySpec<P>> keys,
               CrossCheck<P> cross_check, P defaults = P{}) {
  P params = load(toml_file, keys, std::move(defaults));
  const std::string problem = cross_check(params);
  if (!problem.empty()) fail(toml_file.string(), problem.substr(0, problem.find(' ')), problem);
  return params;
}

// validate() plus the cross-key check: std::invalid_argument("<what>: <problem>").
template <class P>
void validate_checked(std::string_view what, const P& params, std::span<const KeySpec<P>> keys,
                      CrossCheck<P> cross_check) {
  validate(what, params, keys);
  const std::string problem = cross_check(params);
  if (!problem.empty()) throw std::invalid_argument(std::string(what) + ": " + problem);
}

// The H-bridge's dead time must fit in a PWM period (every plant with an H-bridge checks it).
inline std::string hbridge_problem(const HBridgeParams& h) {
  if (h.dead_time_s * h.pwm_frequency_hz < 1.0) return {};
  return "hbridge.dead_time_s = " + format_number(h.dead_time_s) +
         ": longer than a PWM period; allowed < 1 / pwm_frequency_hz";
}

template <class P>
std::vector<ConfigKeyInfo> key_infos(std::span<const KeySpec<P>> keys, const P& defaults_in) {
  P defaults = defaults_in;
  std::vector<ConfigKeyInfo> out;
  for (const auto& spec : keys) {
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
        case ValueKind::kChoice:
          info.default_value =
              "\"" +
              std::string(spec.choices[static_cast<std::size_t>(spec.get_choice(defaults))]) + "\"";
          break;
      }
    }
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace hil::plant::config_schema
