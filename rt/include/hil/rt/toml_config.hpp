#pragma once
// Strict TOML readers that raise hil::rt::ConfigError in the one wording (config_error.hpp):
// typed, range-checked values (NaN and ±inf rejected), unknown sections and keys rejected, and
// CLI11's --config errors translated into the same wording.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "hil/rt/config_error.hpp"

namespace hil::rt::config {

std::string_view type_name(toml::node_type type);  // "float", "integer", "table", ...
// The value as the user wrote it (near enough): 3, 8192.0, nan, "text", true, <array>.
std::string value_text(const toml::node& node);

// Throws ConfigError{file, key, value of got (if any), problem, allowed}.
[[noreturn]] void fail(const std::string& file, const std::string& key, const toml::node* got,
                       const std::string& problem, const std::string& allowed,
                       const std::string& expected = "", const std::string& range = "");

// Reads and parses a file; a missing or unreadable file or a syntax error is a ConfigError
// ("FILE: line 3, column 7: TOML syntax error: ...").
toml::table parse_file(const std::string& file);

// One section and the keys it accepts, for reject_unknown().
struct SectionKeys {
  std::string_view section;
  std::span<const std::string_view> keys;
};

// "\"a\" | \"b\""
std::string choices_text(std::span<const std::string_view> choices);

class TomlReader {
 public:
  TomlReader(std::string file, const toml::table& root) : file_(std::move(file)), root_(root) {}

  const std::string& file() const { return file_; }
  const toml::table& root() const { return root_; }

  // Everything in the document must be one of the sections (a table) and their keys; top-level
  // string keys in `free_text_keys` (e.g. "description") are allowed too.
  void reject_unknown(std::span<const SectionKeys> schema,
                      std::span<const std::string_view> free_text_keys = {}) const;
  // The section, or nullptr when absent; a ConfigError when it is not a table.
  const toml::table* section(std::string_view name) const;

  // `key` is the dotted path ("run.duration_s"). Absent: nullopt, or a ConfigError if required.
  // Integers are accepted as numbers.
  std::optional<double> number(const std::string& key, Range range, bool required = false) const;
  std::optional<std::int64_t> integer(const std::string& key, Range range,
                                      bool required = false) const;
  std::optional<bool> boolean(const std::string& key, bool required = false) const;
  std::optional<std::string> string(const std::string& key, bool required = false) const;
  // The index of the value in `choices`.
  std::optional<std::size_t> choice(const std::string& key,
                                    std::span<const std::string_view> choices,
                                    bool required = false) const;
  // Absent: empty.
  std::vector<std::string> strings(const std::string& key) const;

  [[noreturn]] void fail(const std::string& key, const toml::node* got, const std::string& problem,
                         const std::string& allowed, const std::string& expected = "",
                         const std::string& range = "") const {
    config::fail(file_, key, got, problem, allowed, expected, range);
  }

 private:
  const toml::node* find(const std::string& key, bool required, const std::string& allowed) const;

  std::string file_;
  const toml::table& root_;
};

// A CLI11 error raised while reading `--config FILE` (CLI::ParseError::what()), in the one
// wording naming the file and the key:
//   "INI was not able to parse motor.kp"            -> FILE: motor.kp: unknown key; allowed ...
//   "--duration: Value nan not in range 0 to 1e6"   -> FILE: duration = nan: ...; allowed [0, 1e6]
//   "Could not convert: --duration = abc"           -> FILE: duration = abc: wrong type; ...
// `known_keys` (option names without dashes) go into the "allowed" of an unknown key. Messages
// it does not recognise keep their text as the problem, still prefixed by the file.
ConfigError config_error_from_cli(const std::string& config_file, const std::string& cli_message,
                                  std::span<const std::string> known_keys = {});

}  // namespace hil::rt::config
