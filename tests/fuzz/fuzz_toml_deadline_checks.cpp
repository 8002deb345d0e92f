// TOML reader: hil::monitor::load_checks_config (any bytes as the file).
#include "hil/monitor/deadline_checks.hpp"

#include "fuzz_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return hil::fuzz::fuzz_toml(
      data, size, [](const std::string& path) { (void)hil::monitor::load_checks_config(path); });
}
