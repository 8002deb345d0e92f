#pragma once
// One TOML reader per harness (fuzz_toml_*.cpp): the input goes through the reader's own path
// entry point; a ConfigError naming the file is the documented outcome for a bad file, anything
// else thrown is a finding (libFuzzer reports it as an uncaught exception / abort).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <typeinfo>

#include "fuzz_support.hpp"
#include "hil/rt/config_error.hpp"

namespace hil::fuzz {

template <class Load>
int fuzz_toml(const uint8_t* data, std::size_t size, Load&& load) {
  static MemFile file("fuzz.toml");
  const std::string& path = file.write(as_text(data, size));
  try {
    load(path);
  } catch (const hil::rt::ConfigError& e) {
    expect_names(e, path);
  } catch (const std::exception& e) {
    finding(std::string("not a ConfigError: ") + typeid(e).name() + ": " + e.what());
  }
  return 0;
}

}  // namespace hil::fuzz
