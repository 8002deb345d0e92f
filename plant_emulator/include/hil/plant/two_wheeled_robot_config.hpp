#pragma once
// Loading and validating two-wheeled-robot parameters from TOML (docs/config.md).
#include <filesystem>
#include <vector>

#include "hil/plant/config_error.hpp"
#include "hil/plant/config_keys.hpp"
#include "hil/plant/two_wheeled_robot_params.hpp"

namespace hil::plant {

// Throws ConfigError naming the file, the key and the allowed range (see load_rwp_params).
TwoWheeledRobotParams load_two_wheeled_robot_params(const std::filesystem::path& toml_file);
// Throws std::invalid_argument ("TwoWheeledRobotParams: <key> = <value>: ...; allowed <range>").
void validate_two_wheeled_robot_params(const TwoWheeledRobotParams& params);
std::vector<ConfigKeyInfo> two_wheeled_robot_config_keys();

}  // namespace hil::plant
