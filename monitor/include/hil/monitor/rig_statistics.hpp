#pragma once
// Everything hil-monitor accumulates about one rig: sequence accounting, rig->monitor latency and
// the values of the current one-second window.

#include <cstdint>

#include "hil/monitor/sequence_tracker.hpp"
#include "hil/monitor/telemetry_sample.hpp"
#include "hil/rt/latency_histogram.hpp"

namespace hil::monitor {

// One summary line's worth of values, for the window closed by RigStatistics::close_window.
struct WindowSummary {
  uint64_t samples = 0;  // received in the window
  double rate_hz = 0;
  uint64_t last_seq = 0;
  uint64_t gap_events_total = 0, missing_total = 0;
  // The judged angle (the port table's judged_state; state 0 until a table names one), wrapped to
  // [-180, 180): max of its magnitude over the window, deg. False: no sample had that state.
  bool has_angle = false;
  double max_abs_angle_deg = 0;
  int64_t wakeup_latency_max_ns = 0;  // max over the window
  uint64_t overruns_total = 0;        // from the latest sample
  uint64_t frames_sent = 0, frames_received = 0, frames_bad = 0;
  int64_t dut_latency_last_ns = -1;
  bool dut_alive = false;
};

class RigStatistics {
 public:
  // receive_time_ns: monitor CLOCK_MONOTONIC at the take. RT-safe (no allocation).
  void add(const TelemetrySample& s, int64_t receive_time_ns) noexcept;
  // Which state the window's angle is (hil_ports judged_state); 0 until set.
  void set_judged_state(uint8_t index) noexcept { judged_state_ = index; }
  // Summarises the window that started at the previous close (or the first sample) and starts a
  // new one at now_ns.
  WindowSummary close_window(int64_t now_ns) noexcept;

  const SequenceTracker& sequence() const noexcept { return sequence_; }
  // receive time - rig_time_ns of each sample (same host, same CLOCK_MONOTONIC).
  const rt::LatencyHistogram& latency() const noexcept { return latency_; }
  const TelemetrySample& latest() const noexcept { return latest_; }
  bool end_of_run_seen() const noexcept { return end_of_run_seen_; }
  int64_t last_receive_time_ns() const noexcept { return last_receive_ns_; }
  // Samples per second of rig time: (received - 1) / (latest - earliest rig_time_ns). Uses the
  // rig's clock so that delivery bursts at the monitor do not distort it. 0 below 2 samples.
  double rate_hz() const noexcept;

 private:
  SequenceTracker sequence_;
  rt::LatencyHistogram latency_;
  TelemetrySample latest_{};
  bool end_of_run_seen_ = false;
  int64_t rig_time_min_ns_ = 0, rig_time_max_ns_ = 0, last_receive_ns_ = 0;

  // current window
  int64_t window_start_ns_ = 0;
  bool window_started_ = false;
  uint64_t window_samples_ = 0;
  uint8_t judged_state_ = 0;
  bool window_has_angle_ = false;
  double window_max_abs_angle_rad_ = 0;
  int64_t window_wakeup_max_ns_ = 0;
};

}  // namespace hil::monitor
