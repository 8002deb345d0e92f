#pragma once
// Loading and validating Bytronics cart-pendulum parameters from TOML (docs/config.md).
#include <filesystem>
#include <vector>

#include "hil/plant/cart_pendulum_params.hpp"
#include "hil/plant/config_error.hpp"
#include "hil/plant/config_keys.hpp"

namespace hil::plant {

// Throws ConfigError naming the file, the key and the allowed range (see load_rwp_params).
CartPendulumParams load_cart_pendulum_params(const std::filesystem::path& toml_file);
// Throws std::invalid_argument ("CartPendulumParams: <key> = <value>: ...; allowed <range>").
void validate_cart_pendulum_params(const CartPendulumParams& params);
std::vector<ConfigKeyInfo> cart_pendulum_config_keys();

}  // namespace hil::plant
