#pragma once
// Error for bad configuration input: hil::rt::ConfigError, whose message always names the file
// and the key and says what is allowed: "<file>: <key> = <value>: <problem>; allowed <range>".
#include "hil/rt/config_error.hpp"

namespace hil::plant {

using ConfigError = hil::rt::ConfigError;

}  // namespace hil::plant
