#pragma once
// Text helpers for configuration error messages (private to hil_plant): hil::rt's, so plant
// messages read like every other configuration error.
#include "hil/rt/config_error.hpp"

namespace hil::plant::config_text {

// Shortest readable form: 10000, 0.0012, 1e6, -3.
using hil::rt::config::format_number;
// A numeric interval with open or closed ends; contains() rejects NaN and ±inf.
using hil::rt::config::Range;

}  // namespace hil::plant::config_text
