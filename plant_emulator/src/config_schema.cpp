#include "config_schema.hpp"

namespace hil::plant::config_schema {

void fail(const std::string& file, const std::string& key, const std::string& text) {
  throw ConfigError(file, key, file + ": " + text);
}

}  // namespace hil::plant::config_schema
