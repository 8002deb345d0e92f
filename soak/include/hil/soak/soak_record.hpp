#pragma once
// What a soak run leaves in its directory, read back for the report. The layout is the one
// `hil-soak run` writes (and /work/soak-2h/run.sh wrote before it existed):
//   resources.csv  t_s,rig_rss_kib,rig_fds,mon_rss_kib,mon_fds,fw_rss_kib,fw_fds[,load1]
//   monitor.txt    hil-monitor's output: one line per second per rig, then its final report
//   rig.txt        hil-rig's log and final text report ("rig exit N" appended by the runner)
//   rig.json, monitor.json   the final reports (absent or empty while a run is still going)
//   run.json       written by `hil-soak run`: start time, commands, exit codes (optional)
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hil::soak {

// One process's resource use over time (only the samples where the process existed).
struct ResourceSeries {
  std::string name;  // rig, monitor, firmware
  std::vector<double> t_s, rss_kib, fds;
};

// One of hil-monitor's per-second lines; absent values (printed "-") are negative.
struct MonitorSecond {
  double t_s = 0;  // index + 1 (the monitor prints once per second)
  double rate_hz = 0;
  double gap_events_total = 0, missing_total = 0;
  double wakeup_max_us = -1;
  double overruns_total = 0;
  double frames_sent = 0, frames_received = 0, frames_bad = 0;
  double dut_latency_us = -1;
  bool dut_alive = false;
};

struct LogVolume {
  std::string file;
  double bytes = 0;
  double lines = 0;
};

struct SoakRecord {
  std::string dir;
  std::vector<ResourceSeries> processes;  // rig, monitor, firmware
  std::vector<double> load1_t_s, load1;   // load average samples, if recorded
  std::vector<MonitorSecond> seconds;
  std::vector<LogVolume> logs;
  double dut_silent_events = 0;  // "event dut_silent" lines in rig.txt
  std::optional<int> rig_exit, monitor_exit;
  nlohmann::json rig_report;      // null when rig.json is missing or empty (run not finished)
  nlohmann::json monitor_report;  // null likewise
  nlohmann::json run_info;        // run.json or null
  double duration_s = 0;          // longest time axis seen (resources or monitor lines)
  double cut_at_s = -1;           // until_s of load_soak_record, or -1
};

// A malformed value in a line that is otherwise in a recognised format (a monitor line, an
// "... exit N" line, a log timestamp): which field and what text. load_soak_record rethrows it as
// std::runtime_error "FILE:LINE: MESSAGE".
class SoakFieldError : public std::runtime_error {
 public:
  SoakFieldError(const std::string& field, const std::string& message)
      : std::runtime_error(field + ": " + message), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// Reads a run directory; throws std::runtime_error naming the file (and, for a malformed value,
// the line and the field) when one is malformed.
// `rig_name` selects the monitor lines ("" = the first rig seen). until_s >= 0 keeps only what
// was recorded in the first until_s seconds (resources, monitor lines, timestamped rig log lines)
// and drops monitor.json (it covers the whole run): for a record whose tail is unusable.
SoakRecord load_soak_record(const std::string& dir, const std::string& rig_name = "",
                            double until_s = -1);

// Parses one per-second line of hil-monitor; false if the line is not one. A line that is one
// (it starts "[RIG] NUMBER Hz seq ") but has a malformed value after one of the labels throws
// SoakFieldError. Hand-written and linear in the line's length (no std::regex: libstdc++'s
// recursion overflowed the stack on a 30 000-character line).
bool parse_monitor_line(const std::string& line, std::string& rig, MonitorSecond& out);

// Seconds since the epoch of a "[YYYY-MM-DD HH:MM:SS.mmm]" spdlog prefix; nullopt if the line
// does not start with one. A prefix of that shape with a field out of range (year outside
// 1970..9999, month 1..12, day 1..31, hour 0..23, minute 0..59, second [0, 61)) throws
// SoakFieldError.
std::optional<double> parse_log_time_s(const std::string& line);

// The N of a "WHO exit N" line (as the runner appends to rig.txt / monitor.txt); nullopt if the
// line is not one; SoakFieldError if N is not an int.
std::optional<int> parse_exit_line(const std::string& line, const std::string& who);

}  // namespace hil::soak
