#include "hil/monitor/rig_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hil/rt/angle.hpp"

namespace hil::monitor {

void RigStatistics::add(const TelemetrySample& s, int64_t receive_time_ns) noexcept {
  const bool first = sequence_.empty();
  sequence_.observe(s.seq);
  latency_.record(receive_time_ns - s.rig_time_ns);
  if (first) {
    rig_time_min_ns_ = rig_time_max_ns_ = s.rig_time_ns;
  } else {
    rig_time_min_ns_ = std::min(rig_time_min_ns_, s.rig_time_ns);
    rig_time_max_ns_ = std::max(rig_time_max_ns_, s.rig_time_ns);
  }
  // A late sample must not overwrite newer counters.
  if (first || s.seq >= latest_.seq) latest_ = s;
  end_of_run_seen_ = end_of_run_seen_ || s.end_of_run;
  last_receive_ns_ = receive_time_ns;

  if (!window_started_) {
    window_started_ = true;
    window_start_ns_ = receive_time_ns;
  }
  ++window_samples_;
  if (s.state_count > judged_state_) {
    // Wrapped, as the rig judges it: a pendulum that went round is upright again.
    const double angle = std::abs(rt::wrap_angle_rad(s.state[judged_state_]));
    window_max_abs_angle_rad_ =
        window_has_angle_ ? std::max(window_max_abs_angle_rad_, angle) : angle;
    window_has_angle_ = true;
  }
  window_wakeup_max_ns_ = window_samples_ == 1
                              ? s.wakeup_latency_max_ns
                              : std::max(window_wakeup_max_ns_, s.wakeup_latency_max_ns);
}

WindowSummary RigStatistics::close_window(int64_t now_ns) noexcept {
  WindowSummary w;
  w.samples = window_samples_;
  const int64_t span_ns = now_ns - window_start_ns_;
  w.rate_hz = (window_started_ && span_ns > 0)
                  ? static_cast<double>(window_samples_) * 1e9 / static_cast<double>(span_ns)
                  : 0.0;
  w.last_seq = sequence_.highest_seq();
  w.gap_events_total = sequence_.gap_events();
  w.missing_total = sequence_.missing();
  w.has_angle = window_has_angle_;
  w.max_abs_angle_deg = window_max_abs_angle_rad_ * 180.0 / std::numbers::pi;
  w.wakeup_latency_max_ns = window_wakeup_max_ns_;
  w.overruns_total = latest_.overruns_total;
  w.frames_sent = latest_.frames_sent;
  w.frames_received = latest_.frames_received;
  w.frames_bad = latest_.frames_bad;
  w.dut_latency_last_ns = latest_.dut_latency_last_ns;
  w.dut_alive = latest_.dut_alive;

  window_started_ = !sequence_.empty();  // no rate before the first sample
  window_start_ns_ = now_ns;
  window_samples_ = 0;
  window_has_angle_ = false;
  window_max_abs_angle_rad_ = 0;
  window_wakeup_max_ns_ = 0;
  return w;
}

double RigStatistics::rate_hz() const noexcept {
  const uint64_t n = sequence_.received();
  const int64_t span_ns = rig_time_max_ns_ - rig_time_min_ns_;
  if (n < 2 || span_ns <= 0) return 0.0;
  return static_cast<double>(n - 1) * 1e9 / static_cast<double>(span_ns);
}

}  // namespace hil::monitor
