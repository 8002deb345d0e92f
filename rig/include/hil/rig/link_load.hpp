#pragma once
// Says at start-up what the configured frame rates need of the link: the CAN bus load (worst-case
// bit stuffing) or the share of a UART's byte rate. A link too slow for the rates queues and drops.
#include <cstddef>

#include "hil/rig/rig_options.hpp"

namespace hil::rig {

// Logs the estimate (a warning above 70 %).
void log_link_load(const RigOptions& options, std::size_t sensor_channels,
                   std::size_t actuator_channels);

}  // namespace hil::rig
