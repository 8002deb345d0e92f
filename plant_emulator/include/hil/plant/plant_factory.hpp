#pragma once
// Creates a plant by name from its TOML preset.
#include <filesystem>
#include <memory>
#include <span>
#include <string_view>

#include "hil/plant/config_error.hpp"
#include "hil/plant/plant.hpp"

namespace hil::plant {

// Names make_plant accepts ("rwp", "cart_pendulum", "two_wheeled_robot").
std::span<const std::string_view> plant_names() noexcept;

// Throws ConfigError for an unknown plant name (listing the allowed names) or a bad preset.
std::unique_ptr<Plant> make_plant(std::string_view plant_name,
                                  const std::filesystem::path& toml_file);

}  // namespace hil::plant
