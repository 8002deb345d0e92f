// TOML reader: hil::soak::load_soak_config (any bytes as the file).
#include "hil/soak/soak_config.hpp"

#include "fuzz_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return hil::fuzz::fuzz_toml(
      data, size, [](const std::string& path) { (void)hil::soak::load_soak_config(path); });
}
