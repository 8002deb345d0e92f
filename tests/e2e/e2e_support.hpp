#pragma once
// Shared by the end-to-end tests: rig names that cannot collide on the shared DDS domain, and the
// JSON reports the programs write.
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "process.hpp"

namespace hil::test {

// Unique on the shared DDS domain (another test run, a soak, a developer's rig).
inline std::string unique_rig_name(const std::string& what) {
  return "e2e-" + what + "-" + std::to_string(::getpid());
}

inline nlohmann::json load_json(const std::string& path) {
  const std::string text = read_file(path);
  if (text.empty()) throw std::runtime_error("missing or empty JSON report " + path);
  return nlohmann::json::parse(text);
}

}  // namespace hil::test
