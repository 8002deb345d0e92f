#include "hil/monitor/telemetry_monitor.hpp"

#include <utility>

#include <fmt/format.h>

namespace hil::monitor {

namespace {

std::string format_us(int64_t ns) {
  if (ns < 0) return "-";
  return fmt::format("{:.1f} us", static_cast<double>(ns) / 1e3);
}

nlohmann::json rig_json(const RigStatistics& r) {
  const SequenceTracker& q = r.sequence();
  const rt::LatencyHistogram& l = r.latency();
  return {
      {"samples_received", q.received()},
      {"first_seq", q.first_seq()},
      {"last_seq", q.highest_seq()},
      {"gap_events", q.gap_events()},
      {"missing_samples", q.missing()},
      {"duplicates", q.duplicates()},
      {"out_of_order", q.late()},
      {"rate_hz", r.rate_hz()},
      {"end_of_run", r.end_of_run_seen()},
      {"latency_ns",
       {{"count", l.count()},
        {"p50", l.percentile_ns(0.50)},
        {"p99", l.percentile_ns(0.99)},
        {"max", l.max_ns()},
        {"negative", l.negative()}}},
      {"last_sample",
       {{"sim_time_s", r.latest().sim_time_s},
        {"overruns_total", r.latest().overruns_total},
        {"cycles_total", r.latest().cycles_total},
        {"frames_sent", r.latest().frames_sent},
        {"frames_received", r.latest().frames_received},
        {"frames_bad", r.latest().frames_bad},
        {"dut_latency_last_ns", r.latest().dut_latency_last_ns},
        {"dut_alive", r.latest().dut_alive}}},
  };
}

}  // namespace

TelemetryMonitor::TelemetryMonitor(std::string rig_filter) : rig_filter_(std::move(rig_filter)) {}

bool TelemetryMonitor::accept(const ReceivedTelemetry& r) {
  const std::string_view rig = r.rig();
  if (!rig_filter_.empty() && rig != rig_filter_) {
    ++ignored_;
    return false;
  }
  auto it = rigs_.find(rig);
  if (it == rigs_.end()) {
    it = rigs_.emplace(std::string(rig), RigStatistics{}).first;
    if (const auto j = judged_states_.find(rig); j != judged_states_.end()) {
      it->second.set_judged_state(j->second);
    }
  }
  it->second.add(r.sample, r.receive_time_ns);
  return true;
}

void TelemetryMonitor::set_judged_state(std::string_view rig, uint8_t index) {
  // Kept apart from rigs_: a port table alone is no telemetry received.
  judged_states_.insert_or_assign(std::string(rig), index);
  if (const auto it = rigs_.find(rig); it != rigs_.end()) it->second.set_judged_state(index);
}

bool TelemetryMonitor::all_ended() const {
  if (rigs_.empty()) return false;
  for (const auto& [name, stats] : rigs_) {
    if (!stats.end_of_run_seen()) return false;
  }
  return true;
}

uint64_t TelemetryMonitor::received() const {
  uint64_t n = 0;
  for (const auto& [name, stats] : rigs_) n += stats.sequence().received();
  return n;
}

std::vector<std::pair<std::string, WindowSummary>> TelemetryMonitor::close_windows(int64_t now_ns) {
  std::vector<std::pair<std::string, WindowSummary>> out;
  for (auto& [name, stats] : rigs_) {
    const WindowSummary w = stats.close_window(now_ns);
    if (w.samples > 0 || !stats.end_of_run_seen()) out.emplace_back(name, w);
  }
  return out;
}

std::vector<std::string> TelemetryMonitor::close_second(int64_t now_ns) {
  std::vector<std::string> lines;
  for (const auto& [name, w] : close_windows(now_ns)) lines.push_back(format_summary_line(name, w));
  return lines;
}

nlohmann::json TelemetryMonitor::report_json(std::string_view ended_by, double elapsed_s,
                                             uint64_t dds_samples_lost) const {
  nlohmann::json rigs = nlohmann::json::object();
  for (const auto& [name, stats] : rigs_) rigs[name] = rig_json(stats);
  return {
      {"ended_by", std::string(ended_by)},
      {"elapsed_s", elapsed_s},
      {"rig_filter", rig_filter_.empty() ? nlohmann::json(nullptr) : nlohmann::json(rig_filter_)},
      {"samples_received", received()},
      {"samples_ignored", ignored_},
      {"dds_samples_lost", dds_samples_lost},
      {"rigs", rigs},
  };
}

std::string TelemetryMonitor::report_text(std::string_view ended_by, double elapsed_s,
                                          uint64_t dds_samples_lost) const {
  std::string out =
      fmt::format("hil-monitor report: ended by {} after {:.1f} s\n", ended_by, elapsed_s);
  for (const auto& [name, r] : rigs_) {
    const SequenceTracker& q = r.sequence();
    const rt::LatencyHistogram& l = r.latency();
    out += fmt::format(
        "  rig '{}': {} samples, seq {}..{}, gaps {} ({} missing), duplicates {}, "
        "out-of-order {}, rate {:.1f} Hz, end_of_run {}\n",
        name, q.received(), q.first_seq(), q.highest_seq(), q.gap_events(), q.missing(),
        q.duplicates(), q.late(), r.rate_hz(), r.end_of_run_seen() ? "yes" : "no");
    out += fmt::format("    latency rig->monitor: p50 {}, p99 {}, max {} ({} samples)\n",
                       format_us(l.percentile_ns(0.50)), format_us(l.percentile_ns(0.99)),
                       format_us(l.max_ns()), l.count());
  }
  out += fmt::format(
      "  total: {} samples from {} rig(s), {} from other rigs ignored, DDS "
      "sample_lost {}\n",
      received(), rigs_.size(), ignored_, dds_samples_lost);
  return out;
}

std::string format_summary_line(std::string_view rig, const WindowSummary& w) {
  return fmt::format(
      "[{}] {:.1f} Hz seq {} gaps {} ({} missing) |angle| max {} wake max {} overruns {} "
      "frames s/r/bad {}/{}/{} dut lat {} {}",
      rig, w.rate_hz, w.last_seq, w.gap_events_total, w.missing_total,
      w.has_angle ? fmt::format("{:.2f} deg", w.max_abs_angle_deg) : std::string("-"),
      format_us(w.wakeup_latency_max_ns), w.overruns_total, w.frames_sent, w.frames_received,
      w.frames_bad, format_us(w.dut_latency_last_ns), w.dut_alive ? "alive" : "DEAD");
}

}  // namespace hil::monitor
