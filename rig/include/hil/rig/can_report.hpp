#pragma once
// The CAN part of the end-of-run report: the transport's counters and the log's.
#include <nlohmann/json.hpp>
#include <string>

#include "hil/link/can_frame_log.hpp"
#include "hil/link/can_link.hpp"
#include "hil/rig/rig_options.hpp"

namespace hil::rig {

// log may be null (no --can-log).
nlohmann::json can_report_json(const RigOptions& options, const link::CanStats& stats,
                               const link::CanFrameLog* log);
// One line for the text report, from the JSON above.
std::string can_report_text(const nlohmann::json& can);

}  // namespace hil::rig
