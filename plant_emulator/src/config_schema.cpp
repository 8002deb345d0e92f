#include "config_schema.hpp"

namespace hil::plant::config_schema {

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

void fail(const std::string& file, const std::string& key, const std::string& text) {
  throw ConfigError(file, key, file + ": " + text);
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

toml::table parse(const std::string& file) {
  const std::string text = read_file(file);
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    fail(file, "",
         "line " + std::to_string(begin.line) + ", column " + std::to_string(begin.column) +
             ": TOML syntax error: " + std::string(e.description()));
  }
}

}  // namespace hil::plant::config_schema
