#pragma once
// Table-driven strict TOML loading, shared by every plant's configuration (private to hil_plant).
// One KeySpec per accepted key says where it lives, what it accepts and which field of the
// parameter struct it fills; the same table drives loading, validation of programmatically built
// parameters, and the key listing the documentation test checks.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "config_text.hpp"
#include "hil/plant/config_error.hpp"
#include "hil/plant/config_keys.hpp"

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
  std::string out;
  for (const auto c : spec.choices) out += (out.empty() ? "\"" : " | \"") + std::string(c) + "\"";
  return out;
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

template <class P>
std::string expected_text(const KeySpec<P>& spec) {
  switch (spec.kind) {
    case ValueKind::kNumber:
      return "number in " + spec.range.text();
    case ValueKind::kInteger:
      return "integer in " + spec.range.text();
    case ValueKind::kBoolean:
      return "boolean " + std::string(kBooleanAllowed);
    case ValueKind::kChoice:
      return "string " + choices_text(spec);
  }
  return {};
}

std::string_view type_name(toml::node_type type);
std::string value_text(const toml::node& node);
[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& text);
std::string read_file(const std::string& file);
toml::table parse(const std::string& file);
std::string join(const std::vector<std::string>& items);

template <class P>
[[noreturn]] void fail_value(const std::string& file, const KeySpec<P>& spec,
                             const toml::node& node, const std::string& problem,
                             const std::string& allowed) {
  const std::string path = key_path(spec);
  fail(file, path, path + " = " + value_text(node) + ": " + problem + "; allowed " + allowed);
}

template <class P>
void apply(const std::string& file, const KeySpec<P>& spec, const toml::node& node, P& p) {
  const auto wrong_type = [&] {
    fail_value(file, spec, node, "wrong type (" + std::string(type_name(node.type())) + ")",
               expected_text(spec));
  };
  switch (spec.kind) {
    case ValueKind::kNumber: {
      double value = 0.0;
      if (const auto* i = node.as_integer()) {
        value = static_cast<double>(i->get());
      } else if (const auto* f = node.as_floating_point()) {
        value = f->get();
      } else {
        wrong_type();
      }
      if (!spec.range.contains(value)) {
        fail_value(file, spec, node, "out of range", spec.range.text());
      }
      *spec.number(p) = value;
      return;
    }
    case ValueKind::kInteger: {
      const auto* i = node.as_integer();
      if (i == nullptr) wrong_type();
      if (!spec.range.contains(static_cast<double>(i->get()))) {
        fail_value(file, spec, node, "out of range", spec.range.text());
      }
      *spec.integer(p) = static_cast<std::int32_t>(i->get());
      return;
    }
    case ValueKind::kBoolean: {
      const auto* b = node.as_boolean();
      if (b == nullptr) wrong_type();
      *spec.boolean(p) = b->get();
      return;
    }
    case ValueKind::kChoice: {
      const auto* s = node.as_string();
      if (s == nullptr) wrong_type();
      for (std::size_t c = 0; c < spec.choices.size(); ++c) {
        if (s->get() == spec.choices[c]) {
          spec.set_choice(p, static_cast<int>(c));
          return;
        }
      }
      fail_value(file, spec, node, "unknown value", choices_text(spec));
    }
  }
}

template <class P>
std::vector<std::string_view> section_names(std::span<const KeySpec<P>> keys) {
  std::vector<std::string_view> names;
  for (const auto& spec : keys) {
    bool seen = false;
    for (const auto n : names) seen = seen || n == spec.section;
    if (!seen) names.push_back(spec.section);
  }
  return names;
}

// Rejects anything in the document that no KeySpec (or the description) accepts.
template <class P>
void reject_unknown_keys(const std::string& file, const toml::table& root,
                         std::span<const KeySpec<P>> keys) {
  const auto sections = section_names(keys);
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
      for (const auto& spec : keys) {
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

// Loads file into a copy of defaults. Absent optional keys keep the defaults.
template <class P>
P load(const std::filesystem::path& toml_file, std::span<const KeySpec<P>> keys, P params) {
  const std::string file = toml_file.string();
  const toml::table root = parse(file);
  reject_unknown_keys(file, root, keys);
  for (const auto& spec : keys) {
    const toml::node* node = nullptr;
    if (const auto* section = root[spec.section].as_table()) node = section->get(spec.key);
    if (node == nullptr) {
      if (spec.required) {
        const std::string path = key_path(spec);
        fail(file, path, path + ": missing required key; allowed " + allowed_text(spec));
      }
      continue;
    }
    apply(file, spec, *node, params);
  }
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
