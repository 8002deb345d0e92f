#pragma once
// Loading and validating reaction-wheel-pendulum parameters from TOML (see docs/config.md).
#include <filesystem>
#include <string>
#include <vector>

#include "hil/plant/config_error.hpp"
#include "hil/plant/config_keys.hpp"
#include "hil/plant/rwp_params.hpp"

namespace hil::plant {

// Reads a TOML preset. Throws ConfigError naming the file, the key and the allowed range for: a
// missing/unreadable file, TOML syntax errors (with line and column), unknown sections or keys,
// wrong value types, out-of-range values and missing required keys. Optional keys that are absent
// take the defaults documented in docs/config.md (the RwpParams defaults).
RwpParams load_rwp_params(const std::filesystem::path& toml_file);

// Throws std::invalid_argument ("RwpParams: <key> = <value>: out of range; allowed <range>") if
// any parameter is outside the range the TOML loader enforces. Keys use the TOML names.
void validate_rwp_params(const RwpParams& params);

// Every accepted TOML key, for documentation and tooling.
std::vector<ConfigKeyInfo> rwp_config_keys();

}  // namespace hil::plant
