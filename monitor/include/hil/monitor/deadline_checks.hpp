#pragma once
// hil-monitor's deadline checks: declared in a TOML file (config/monitor-checks.toml, reference in
// docs/monitor.md), evaluated on every 1 Hz timing and link statistics sample of every watched rig.
// A violation is one interval of one rig failing one check.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/monitor/rig_topics.hpp"

namespace hil::monitor {

struct ChecksConfig {
  std::string file;    // where it was loaded from ("" if built in code)
  double grace_s = 2;  // intervals ending this soon after a rig's first statistics are not checked

  // [loop] max_overruns_per_s: loop overrun budget per 1 s interval.
  std::optional<uint64_t> max_overruns_per_s;

  // [dut_response]: sensor frame sent -> the actuator frame answering it.
  struct DutResponse {
    std::string statistic = "p99";  // "p50", "p99" or "max" of the interval
    double deadline_ms = 0;
  };
  std::optional<DutResponse> dut_response;

  // [dut_period]: time between consecutive actuator frames.
  struct DutPeriod {
    double expected_ms = 0;
    std::optional<double> tolerance_ms;   // |mean period - expected| <= tolerance
    std::optional<double> max_jitter_ms;  // max(p99 - expected, expected - p1) <= max_jitter
  };
  std::optional<DutPeriod> dut_period;

  // [frame_loss]: (actuator frames lost + bad frames) / (frames expected) per interval.
  struct FrameLoss {
    double max_ratio = 0;
    uint64_t min_frames = 1;  // intervals with fewer frames are not judged
  };
  std::optional<FrameLoss> frame_loss;
};

// Strict: unknown sections or keys, wrong types and out-of-range values throw std::runtime_error
// "<file>: <key> = <value>: <problem>; allowed <range>" (the style of docs/config.md).
ChecksConfig load_checks_config(const std::string& path);

struct Violation {
  std::string rig;
  std::string check;       // loop_overruns, dut_response, dut_period, dut_jitter, frame_loss
  std::string event_kind;  // "deadline_miss" (timing checks) or "fault" (frame_loss)
  double value = 0, limit = 0;
  int64_t rig_time_ns = 0;  // end of the interval, rig clock
  std::string text;         // one line for people
};

class DeadlineChecker {
 public:
  explicit DeadlineChecker(ChecksConfig config);

  std::vector<Violation> on_timing(const TimingStatisticsSample& s);
  std::vector<Violation> on_link(const LinkStatisticsSample& s);

  bool any_failed() const;
  // Intervals (timing + link samples) actually judged by at least one check.
  uint64_t intervals_checked() const { return judged_; }
  const ChecksConfig& config() const { return config_; }

  nlohmann::json report_json() const;
  std::string report_text() const;

 private:
  struct CheckState {
    uint64_t evaluated = 0, violations = 0;
    double worst = 0;  // largest measured value (same unit as the limit)
    double limit = 0;
  };
  struct RigState {
    bool started = false;
    int64_t first_ns = 0;
    std::map<std::string, CheckState, std::less<>> checks;
  };
  bool in_grace(RigState& r, int64_t rig_time_ns) const;
  void judge(RigState& r, std::string_view rig, std::string_view check, std::string_view kind,
             double value, double limit, int64_t rig_time_ns, std::string_view what,
             std::vector<Violation>& out);

  ChecksConfig config_;
  std::map<std::string, RigState, std::less<>> rigs_;
  uint64_t judged_ = 0;
};

}  // namespace hil::monitor
