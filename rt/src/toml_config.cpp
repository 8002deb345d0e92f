#include "hil/rt/toml_config.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace hil::rt::config {
namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

[[noreturn]] void fail_file(const std::string& file, const std::string& problem,
                            const std::string& allowed = "") {
  ConfigDiagnostic d;
  d.file = file;
  d.problem = problem;
  d.allowed = allowed;
  throw ConfigError(std::move(d));
}

std::string wrong_type(const toml::node& node) {
  return "wrong type (" + std::string(type_name(node.type())) + ")";
}

std::string read_text(const std::string& file) {
  std::error_code ec;
  const std::filesystem::path path(file);
  const std::string allowed = "a readable TOML file";
  if (!std::filesystem::exists(path, ec))
    fail_file(file, "cannot open file: does not exist", allowed);
  if (!std::filesystem::is_regular_file(path, ec)) {
    fail_file(file, "cannot open file: not a regular file", allowed);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_file(file, "cannot open file: not readable", allowed);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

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

void fail(const std::string& file, const std::string& key, const toml::node* got,
          const std::string& problem, const std::string& allowed, const std::string& expected,
          const std::string& range) {
  throw ConfigError(ConfigDiagnostic{file, key, got != nullptr ? value_text(*got) : std::string(),
                                     problem, allowed, expected, range});
}

toml::table parse_file(const std::string& file) {
  const std::string text = read_text(file);
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    fail_file(file, "line " + std::to_string(begin.line) + ", column " +
                        std::to_string(begin.column) +
                        ": TOML syntax error: " + std::string(e.description()));
  }
}

std::string choices_text(std::span<const std::string_view> choices) {
  std::string out;
  for (const auto c : choices) out += (out.empty() ? "\"" : " | \"") + std::string(c) + "\"";
  return out;
}

void TomlReader::reject_unknown(std::span<const SectionKeys> schema,
                                std::span<const std::string_view> free_text_keys) const {
  for (const auto& [key, node] : root_) {
    const std::string name(key.str());
    bool free_text = false;
    for (const auto k : free_text_keys) free_text = free_text || k == name;
    if (free_text) {
      if (!node.is_string()) fail(name, &node, wrong_type(node), "string", "string");
      continue;
    }
    const SectionKeys* section = nullptr;
    for (const auto& s : schema) {
      if (s.section == name) section = &s;
    }
    if (section == nullptr) {
      std::vector<std::string> allowed;
      for (const auto& s : schema) allowed.push_back("[" + std::string(s.section) + "]");
      for (const auto k : free_text_keys) allowed.emplace_back(k);
      fail(name, nullptr, "unknown section", join(allowed));
    }
    const auto* table = node.as_table();
    if (table == nullptr) fail(name, &node, wrong_type(node), "table [" + name + "]", "table");
    for (const auto& [sub_key, sub_node] : *table) {
      bool accepted = false;
      std::vector<std::string> allowed;
      for (const auto k : section->keys) {
        allowed.emplace_back(k);
        accepted = accepted || k == sub_key.str();
      }
      if (!accepted) {
        fail(name + "." + std::string(sub_key.str()), nullptr, "unknown key",
             "keys in [" + name + "]: " + join(allowed));
      }
    }
  }
}

const toml::table* TomlReader::section(std::string_view name) const {
  const toml::node* n = root_.get(name);
  if (n == nullptr) return nullptr;
  const std::string key(name);
  if (!n->is_table()) fail(key, n, wrong_type(*n), "table [" + key + "]", "table");
  return n->as_table();
}

const toml::node* TomlReader::find(const std::string& key, bool required,
                                   const std::string& allowed) const {
  const toml::node* n = root_.at_path(key).node();
  if (n == nullptr && required) fail(key, nullptr, "missing required key", allowed);
  return n;
}

std::optional<double> TomlReader::number(const std::string& key, Range range, bool required) const {
  const toml::node* n = find(key, required, range.text());
  if (n == nullptr) return std::nullopt;
  double v = 0.0;
  if (const auto* i = n->as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = n->as_floating_point()) {
    v = f->get();
  } else {
    fail(key, n, wrong_type(*n), "number in " + range.text(), "number", range.text());
  }
  if (!range.contains(v)) fail(key, n, "out of range", range.text(), "number", range.text());
  return v;
}

std::optional<std::int64_t> TomlReader::integer(const std::string& key, Range range,
                                                bool required) const {
  const toml::node* n = find(key, required, range.text());
  if (n == nullptr) return std::nullopt;
  const auto* i = n->as_integer();
  if (i == nullptr) {
    fail(key, n, wrong_type(*n), "integer in " + range.text(), "integer", range.text());
  }
  if (!range.contains(static_cast<double>(i->get()))) {
    fail(key, n, "out of range", range.text(), "integer", range.text());
  }
  return i->get();
}

std::optional<bool> TomlReader::boolean(const std::string& key, bool required) const {
  const toml::node* n = find(key, required, "true | false");
  if (n == nullptr) return std::nullopt;
  const auto* b = n->as_boolean();
  if (b == nullptr) fail(key, n, wrong_type(*n), "boolean true | false", "boolean", "true | false");
  return b->get();
}

std::optional<std::string> TomlReader::string(const std::string& key, bool required) const {
  const toml::node* n = find(key, required, "string");
  if (n == nullptr) return std::nullopt;
  const auto* s = n->as_string();
  if (s == nullptr) fail(key, n, wrong_type(*n), "string", "string");
  return s->get();
}

std::optional<std::size_t> TomlReader::choice(const std::string& key,
                                              std::span<const std::string_view> choices,
                                              bool required) const {
  const std::string allowed = choices_text(choices);
  const toml::node* n = find(key, required, allowed);
  if (n == nullptr) return std::nullopt;
  const auto* s = n->as_string();
  if (s == nullptr) fail(key, n, wrong_type(*n), "string " + allowed, "string", allowed);
  for (std::size_t c = 0; c < choices.size(); ++c) {
    if (s->get() == choices[c]) return c;
  }
  fail(key, n, "unknown value", allowed, "string", allowed);
}

std::vector<std::string> TomlReader::strings(const std::string& key) const {
  std::vector<std::string> out;
  const toml::node* n = find(key, false, "");
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr) fail(key, n, wrong_type(*n), "array of strings", "array of strings");
  for (const auto& e : *a) {
    if (!e.is_string()) {
      fail(key, n, "wrong type (array element " + std::string(type_name(e.type())) + ")",
           "array of strings", "array of strings");
    }
    out.push_back(*e.value<std::string>());
  }
  return out;
}

}  // namespace hil::rt::config

// CLI11 (2.1) wording of the errors it raises while applying a config file.
namespace hil::rt::config {
namespace {

bool unterminated(const std::string& value) {
  if (value.empty() || (value.front() != '"' && value.front() != '\'')) return false;
  return value.size() < 2 || value.back() != value.front();
}

// "0.000000" -> "0", "1000000.000000" -> "1e6"; other text unchanged.
std::string tidy_number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return (end != nullptr && *end == '\0' && !text.empty()) ? format_number(v) : text;
}

bool is_number(const std::string& text) {
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return !text.empty() && end != nullptr && *end == '\0';
}

std::string option_key(std::string name) {
  while (!name.empty() && name.front() == '-') name.erase(0, 1);
  return name;
}

}  // namespace

ConfigError config_error_from_cli(const std::string& config_file, const std::string& cli_message,
                                  std::span<const std::string> known_keys) {
  ConfigDiagnostic d;
  d.file = config_file;
  std::smatch m;
  static const std::regex kUnknown(R"(INI was not able to parse (.+))");
  static const std::regex kRange(R"((--?[^:\s]+): Value (.*) not in range (\S+) to (\S+))");
  static const std::regex kMember(R"((--?[^:\s]+): (.*) not in \{(.*)\})");
  static const std::regex kConvert(R"(Could not convert: (--?\S+) = (.*))");
  static const std::regex kFile(R"((.+) was not readable \(missing\?\))");
  static const std::regex kOption(R"((--?[^:\s]+): (.+))");
  if (std::regex_match(cli_message, m, kUnknown)) {
    std::string key = m[1];
    // A [section] header of an unknown section is reported as "section.++".
    const bool section = key.size() >= 2 && key.compare(key.size() - 2, 2, "++") == 0;
    if (section) key.erase(key.size() - (key.size() >= 3 && key[key.size() - 3] == '.' ? 3 : 2));
    d.key = key;
    d.problem = section ? "unknown section" : "unknown key";
    std::string allowed;
    for (const auto& k : known_keys) allowed += (allowed.empty() ? "" : ", ") + k;
    if (!allowed.empty()) d.allowed = "keys: " + allowed;
  } else if (std::regex_match(cli_message, m, kRange)) {
    d.key = option_key(m[1]);
    d.value = m[2];
    d.expected = "number";
    d.range = "[" + tidy_number(m[3]) + ", " + tidy_number(m[4]) + "]";
    if (unterminated(d.value)) {
      d.problem = "unterminated string";
      d.allowed = "number in " + d.range;
    } else if (!is_number(d.value)) {
      d.problem = "wrong type (not a number)";
      d.allowed = "number in " + d.range;
    } else {
      d.problem = "out of range";
      d.allowed = d.range;
    }
  } else if (std::regex_match(cli_message, m, kMember)) {
    d.key = option_key(m[1]);
    d.value = m[2];
    d.expected = "string";
    std::string choices;
    std::stringstream list(m[3].str());
    for (std::string c; std::getline(list, c, ',');) {
      choices += (choices.empty() ? "\"" : " | \"") + c + "\"";
    }
    d.range = choices;
    d.allowed = choices;
    d.problem = unterminated(d.value) ? "unterminated string" : "unknown value";
  } else if (std::regex_match(cli_message, m, kConvert)) {
    d.key = option_key(m[1]);
    d.value = m[2];
    d.problem = unterminated(d.value) ? "unterminated string" : "wrong type (cannot convert)";
  } else if (std::regex_match(cli_message, m, kFile)) {
    d.problem = "cannot open file: does not exist or not readable";
    d.allowed = "a readable TOML file";
  } else if (std::regex_match(cli_message, m, kOption)) {
    d.key = option_key(m[1]);
    d.problem = m[2];
  } else {
    d.problem = cli_message;
  }
  return ConfigError(std::move(d));
}

}  // namespace hil::rt::config
