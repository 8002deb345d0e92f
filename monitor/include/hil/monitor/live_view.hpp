#pragma once
// hil-monitor --live: a table of every watched rig, redrawn once a second (ANSI clear + home).

#include <string>
#include <utility>
#include <vector>

#include "hil/monitor/rig_directory.hpp"
#include "hil/monitor/rig_statistics.hpp"

namespace hil::monitor {

// windows: the telemetry of the second just closed (TelemetryMonitor::close_windows). ansi: start
// with "clear screen, cursor home" so a terminal shows a refreshing table.
std::string render_live_view(const std::vector<std::pair<std::string, WindowSummary>>& windows,
                             const RigDirectory& rigs, double elapsed_s, bool ansi);

}  // namespace hil::monitor
