#include "hil/plant/plant_factory.hpp"

#include <array>
#include <string>

#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/cart_pendulum_config.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/rwp_config.hpp"
#include "hil/plant/two_wheeled_robot.hpp"
#include "hil/plant/two_wheeled_robot_config.hpp"

namespace hil::plant {
namespace {
constexpr std::array<std::string_view, 3> kPlantNames = {"rwp", "cart_pendulum",
                                                         "two_wheeled_robot"};
}  // namespace

std::span<const std::string_view> plant_names() noexcept {
  return kPlantNames;
}

std::unique_ptr<Plant> make_plant(std::string_view plant_name,
                                  const std::filesystem::path& toml_file) {
  if (plant_name == "rwp") {
    return std::make_unique<ReactionWheelPendulum>(load_rwp_params(toml_file));
  }
  if (plant_name == "cart_pendulum") {
    return std::make_unique<CartPendulum>(load_cart_pendulum_params(toml_file));
  }
  if (plant_name == "two_wheeled_robot") {
    return std::make_unique<TwoWheeledRobot>(load_two_wheeled_robot_params(toml_file));
  }
  std::string allowed;
  for (const auto name : kPlantNames) {
    allowed += (allowed.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  }
  const std::string file = toml_file.string();
  throw ConfigError(file, "plant",
                    file + ": plant = \"" + std::string(plant_name) +
                        "\": unknown plant name; allowed " + allowed);
}

}  // namespace hil::plant
