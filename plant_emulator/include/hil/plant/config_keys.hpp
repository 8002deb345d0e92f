#pragma once
// Description of one accepted configuration key, for documentation and tooling.
#include <string>

namespace hil::plant {

struct ConfigKeyInfo {
  std::string path;           // "motor.gear_ratio"
  std::string allowed;        // "(0, 1000]", "true | false", "\"brake\" | \"coast\""
  std::string default_value;  // "" when required
  bool required = false;
};

}  // namespace hil::plant
