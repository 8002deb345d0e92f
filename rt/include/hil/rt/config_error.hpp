#pragma once
// One wording for every bad-configuration error (plant presets, monitor checks, soak configs,
// hil-rig's --config file):
//
//   FILE: KEY = VALUE: PROBLEM; allowed ALLOWED
//
// e.g. "rwp.toml: motor.gear_ratio = nan: out of range; allowed (0, 1000]". " = VALUE" is left
// out when there is no value (unknown or missing key), "KEY: " for whole-file problems (missing
// file, syntax error). No toml++ here: hil/rt/toml_config.hpp has the readers.
#include <stdexcept>
#include <string>

namespace hil::rt {

struct ConfigDiagnostic {
  std::string file;
  std::string key;       // dotted path ("motor.gear_ratio"); empty for whole-file problems
  std::string value;     // the value as written ("nan", "\"14\"", "<array>"); empty if none
  std::string problem;   // "out of range", "wrong type (string)", "unknown key", ...
  std::string allowed;   // the text after "allowed": "(0, 1000]", "number in (0, 1000]", ...
  std::string expected;  // the expected type ("number", "integer", "boolean", "string", ...)
  std::string range;     // the allowed range or set alone ("(0, 1000]", "\"p50\" | \"p99\"")
};

// The wording above.
std::string format_config_diagnostic(const ConfigDiagnostic& d);

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(ConfigDiagnostic d)
      : std::runtime_error(format_config_diagnostic(d)), d_(std::move(d)) {}
  // For checks that span several keys: `message` is the complete text, already in the wording.
  ConfigError(std::string file, std::string key, const std::string& message)
      : std::runtime_error(message) {
    d_.file = std::move(file);
    d_.key = std::move(key);
    d_.problem = message;
  }

  const std::string& file() const noexcept { return d_.file; }
  const std::string& key() const noexcept { return d_.key; }
  const std::string& value() const noexcept { return d_.value; }
  const std::string& problem() const noexcept { return d_.problem; }
  const std::string& allowed() const noexcept { return d_.allowed; }
  const std::string& expected() const noexcept { return d_.expected; }
  const std::string& range() const noexcept { return d_.range; }

 private:
  ConfigDiagnostic d_;
};

namespace config {

// Shortest readable form: 10000, 0.0012, 1e6, -3, nan, inf.
std::string format_number(double value);

// A numeric interval with open or closed ends; contains() rejects NaN and ±inf.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;

  static constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr Range left_open(double lo, double hi) { return {lo, hi, true, false}; }

  bool contains(double v) const noexcept {
    const bool finite = v - v == 0.0;  // false for NaN and ±inf (std::isfinite is not constexpr)
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return finite && above && below;
  }
  std::string text() const;  // "(0, 10000]"
};

}  // namespace config
}  // namespace hil::rt
