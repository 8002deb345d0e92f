// TOML reader: hil::plant::load_two_wheeled_robot_params (any bytes as the file).
#include "hil/plant/two_wheeled_robot_config.hpp"

#include "fuzz_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return hil::fuzz::fuzz_toml(data, size, [](const std::string& path) {
    (void)hil::plant::load_two_wheeled_robot_params(path);
  });
}
