#pragma once
// The end-of-run report: what the run showed, as text for people and JSON for scripts and tests.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hil/link/framed_link.hpp"
#include "hil/rig/event_log.hpp"
#include "hil/rig/rig_loop.hpp"
#include "hil/rt/periodic_loop.hpp"

namespace hil::rig {

struct RunDescription {
  std::string rig_name, plant, plant_config, link, link_path, dut_command;
  double duration_s = 0, loop_rate_hz = 0, sensor_rate_hz = 0, telemetry_rate_hz = 0;
  double initial_angle_rad = 0;
  // The judged quantity (PlantEntry::judged): name, the unit the report prints and how many of
  // those per unit of RigLoopConfig::judged (deg per rad).
  std::string judged_quantity = "angle from upright", judged_unit = "deg";
  double judged_report_scale = 180.0 / 3.14159265358979323846;
  // The plant's further quantities (PlantEntry::reported), in RigLoopResults::reported_max_abs
  // order.
  struct Reported {
    std::string key, name, unit;
    bool is_count = false;
  };
  std::vector<Reported> reported;
  std::vector<std::string> rt_notes;
  bool rt_fully_granted = false;
  long loop_thread_id = 0;  // kernel TID of the loop thread
};

struct TelemetryFigures {
  uint64_t pushed = 0, queue_drops = 0, published = 0, publish_errors = 0;
  bool enabled = false;
};

nlohmann::json make_report(const RunDescription& run, const RigLoopResults& loop,
                           const rt::LoopStats& timing, const link::LinkStats& link,
                           const TelemetryFigures& telemetry, const RigEventLog& events,
                           const RigLoopConfig& loop_config);

std::string report_to_text(const nlohmann::json& report);

}  // namespace hil::rig
