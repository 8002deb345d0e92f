#pragma once
// hil-monitor's bookkeeping, independent of DDS: which rigs are watched, per-rig statistics,
// end-of-run detection, the per-second lines and the final report (text and JSON).

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/monitor/received_telemetry.hpp"
#include "hil/monitor/rig_statistics.hpp"

namespace hil::monitor {

class TelemetryMonitor {
 public:
  // rig_filter: only samples of that rig are accepted; empty: all rigs.
  explicit TelemetryMonitor(std::string rig_filter = {});

  // Records a sample; false (and counted in ignored()) if it is from a rig not watched.
  bool accept(const ReceivedTelemetry& r);

  // The rig's port table names the state it judges (hil_ports judged_state): the summary's angle.
  void set_judged_state(std::string_view rig, uint8_t index);

  bool any_received() const { return !rigs_.empty(); }
  // True when every watched rig seen so far has sent a sample with end_of_run (false if none seen).
  bool all_ended() const;
  uint64_t received() const;  // over all watched rigs
  uint64_t ignored() const { return ignored_; }

  // One line per rig that received samples in the window or has not ended; closes the windows.
  std::vector<std::string> close_second(int64_t now_ns);
  // The same windows as summaries (rig, summary), for the live view; closes the windows.
  std::vector<std::pair<std::string, WindowSummary>> close_windows(int64_t now_ns);

  // Final report. ended_by: why the monitor stopped ("end_of_run", "idle_timeout", "duration",
  // "signal"); elapsed_s: monitor run time; dds_samples_lost: DDS's own count.
  nlohmann::json report_json(std::string_view ended_by, double elapsed_s,
                             uint64_t dds_samples_lost) const;
  std::string report_text(std::string_view ended_by, double elapsed_s,
                          uint64_t dds_samples_lost) const;

  const std::map<std::string, RigStatistics, std::less<>>& rigs() const { return rigs_; }

 private:
  std::string rig_filter_;
  std::map<std::string, RigStatistics, std::less<>> rigs_;
  std::map<std::string, uint8_t, std::less<>> judged_states_;  // from the port tables
  uint64_t ignored_ = 0;
};

// The per-second line for one rig, e.g.
// "[rig] 1000.0 Hz seq 4999 gaps 0/0 |x0| 12.3 deg wake 45.1 us overruns 0 frames 5/5/0 dut 31.2 us
// alive".
std::string format_summary_line(std::string_view rig, const WindowSummary& w);

}  // namespace hil::monitor
