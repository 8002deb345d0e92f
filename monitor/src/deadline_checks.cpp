// Evaluation of the deadline checks on the rigs' 1 Hz statistics (docs/monitor.md).
#include "hil/monitor/deadline_checks.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "hil/monitor/untrusted_text.hpp"

namespace hil::monitor {

namespace {

double ms(int64_t ns) {
  return static_cast<double>(ns) / 1e6;
}

}  // namespace

DeadlineChecker::DeadlineChecker(ChecksConfig config) : config_(std::move(config)) {}

bool DeadlineChecker::in_grace(RigState& r, int64_t rig_time_ns) const {
  if (!r.started) {
    r.started = true;
    r.first_ns = rig_time_ns;
  }
  // Rig times come over DDS: any int64. The difference saturates instead of overflowing.
  int64_t since_first = 0;
  if (__builtin_sub_overflow(rig_time_ns, r.first_ns, &since_first)) {
    since_first = rig_time_ns < r.first_ns ? std::numeric_limits<int64_t>::min()
                                           : std::numeric_limits<int64_t>::max();
  }
  return static_cast<double>(since_first) < config_.grace_s * 1e9;
}

void DeadlineChecker::judge(RigState& r, std::string_view rig, std::string_view check,
                            std::string_view kind, double value, double limit, int64_t rig_time_ns,
                            std::string_view what, std::vector<Violation>& out) {
  auto it = r.checks.find(check);
  if (it == r.checks.end()) it = r.checks.emplace(std::string(check), CheckState{}).first;
  CheckState& c = it->second;
  c.limit = limit;
  c.worst = c.evaluated == 0 ? value : std::max(c.worst, value);
  ++c.evaluated;
  if (value <= limit) return;
  ++c.violations;
  Violation v;
  v.rig = std::string(rig);
  v.check = std::string(check);
  v.event_kind = std::string(kind);
  v.value = value;
  v.limit = limit;
  v.rig_time_ns = rig_time_ns;
  v.text = fmt::format("[{}] {} {}: {}", rig, kind, check, what);
  out.push_back(std::move(v));
}

std::vector<Violation> DeadlineChecker::on_timing(const TimingStatisticsSample& s) {
  std::vector<Violation> out;
  const std::string_view rig = view(s.rig_name);
  RigState& r = rigs_[std::string(rig)];
  if (in_grace(r, s.rig_time_ns)) return out;
  if (config_.max_overruns_per_s) {
    ++judged_;
    const auto limit = static_cast<double>(*config_.max_overruns_per_s);
    const auto value = static_cast<double>(s.overruns_interval);
    judge(r, rig, "loop_overruns", "deadline_miss", value, limit, s.rig_time_ns,
          fmt::format("{} loop overruns in {:.2f} s > budget {} per s", s.overruns_interval,
                      static_cast<double>(s.interval_ns) / 1e9, *config_.max_overruns_per_s),
          out);
  }
  return out;
}

std::vector<Violation> DeadlineChecker::on_link(const LinkStatisticsSample& s) {
  std::vector<Violation> out;
  const std::string_view rig = view(s.rig_name);
  RigState& r = rigs_[std::string(rig)];
  if (in_grace(r, s.rig_time_ns)) return out;
  bool judged = false;
  if (config_.dut_response && s.actuator_frames > 0) {
    // Before the DUT's first answer there is nothing to time; after it, an interval without any
    // answer is a miss of every deadline.
    const auto& c = *config_.dut_response;
    judged = true;
    if (s.dut_latency_count == 0) {
      judge(r, rig, "dut_response", "deadline_miss", 1e9, c.deadline_ms, s.rig_time_ns,
            fmt::format("no DUT answer in the interval (deadline {} {:.3f} ms)", c.statistic,
                        c.deadline_ms),
            out);
    } else {
      const int64_t ns = c.statistic == "p50"   ? s.dut_latency_p50_ns
                         : c.statistic == "max" ? s.dut_latency_max_ns
                                                : s.dut_latency_p99_ns;
      judge(r, rig, "dut_response", "deadline_miss", ms(ns), c.deadline_ms, s.rig_time_ns,
            fmt::format("DUT response {} {:.3f} ms > deadline {:.3f} ms ({} answers)", c.statistic,
                        ms(ns), c.deadline_ms, s.dut_latency_count),
            out);
    }
  }
  if (config_.dut_period && s.actuator_frames_interval > 0 && s.interval_ns > 0) {
    const auto& c = *config_.dut_period;
    judged = true;
    if (c.tolerance_ms) {
      // The mean period over the interval (its length / frames received): the DUT's control
      // rate. Host noise moves single periods, hardly their mean; skipped periods raise it.
      const double mean_ms = static_cast<double>(s.interval_ns) / 1e6 /
                             static_cast<double>(s.actuator_frames_interval);
      const double dev = std::abs(mean_ms - c.expected_ms);
      judge(
          r, rig, "dut_period", "deadline_miss", dev, *c.tolerance_ms, s.rig_time_ns,
          fmt::format("DUT period {:.3f} ms ({} frames in {:.3f} s) is {:.3f} ms off the "
                      "expected {:.3f} ms (tolerance {:.3f} ms)",
                      mean_ms, s.actuator_frames_interval, static_cast<double>(s.interval_ns) / 1e9,
                      dev, c.expected_ms, *c.tolerance_ms),
          out);
    }
    if (c.max_jitter_ms && s.dut_period_count > 0) {
      const double jitter = std::max(
          {0.0, ms(s.dut_period_p99_ns) - c.expected_ms, c.expected_ms - ms(s.dut_period_p01_ns)});
      judge(r, rig, "dut_jitter", "deadline_miss", jitter, *c.max_jitter_ms, s.rig_time_ns,
            fmt::format("DUT period jitter {:.3f} ms > {:.3f} ms (period p1 {:.3f} / p99 {:.3f} "
                        "/ max {:.3f} ms, expected {:.3f} ms)",
                        jitter, *c.max_jitter_ms, ms(s.dut_period_p01_ns), ms(s.dut_period_p99_ns),
                        ms(s.dut_period_max_ns), c.expected_ms),
            out);
    }
  }
  if (config_.frame_loss) {
    const auto& c = *config_.frame_loss;
    // Counters come over DDS: saturate rather than wrap.
    constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
    uint64_t lost = 0, expected = 0;
    if (__builtin_add_overflow(s.actuator_lost_interval, s.frames_bad_interval, &lost)) lost = kMax;
    if (__builtin_add_overflow(s.actuator_frames_interval, lost, &expected)) expected = kMax;
    if (expected >= c.min_frames) {
      judged = true;
      const double ratio = static_cast<double>(lost) / static_cast<double>(expected);
      judge(r, rig, "frame_loss", "fault", ratio, c.max_ratio, s.rig_time_ns,
            fmt::format("frame loss {:.5f} ({} lost, {} bad of {}) > {:.5f}", ratio,
                        s.actuator_lost_interval, s.frames_bad_interval, expected, c.max_ratio),
            out);
    }
  }
  if (judged) ++judged_;
  return out;
}

bool DeadlineChecker::any_failed() const {
  for (const auto& [rig, r] : rigs_) {
    for (const auto& [name, c] : r.checks) {
      if (c.violations > 0) return true;
    }
  }
  return false;
}

nlohmann::json DeadlineChecker::report_json() const {
  nlohmann::json rigs = nlohmann::json::object();
  for (const auto& [rig, r] : rigs_) {
    nlohmann::json checks = nlohmann::json::object();
    for (const auto& [name, c] : r.checks) {
      checks[name] = {{"evaluated", c.evaluated},
                      {"violations", c.violations},
                      {"worst", c.worst},
                      {"limit", c.limit},
                      {"passed", c.violations == 0}};
    }
    // Rig names come over DDS unchecked: any bytes, and JSON needs UTF-8.
    rigs[valid_utf8(rig)] = checks;
  }
  return {{"config", config_.file},
          {"intervals_checked", judged_},
          {"failed", any_failed()},
          {"rigs", rigs}};
}

std::string DeadlineChecker::report_text() const {
  std::string out = fmt::format("  checks ({}): {} intervals judged, {}\n", config_.file, judged_,
                                any_failed() ? "FAILED" : "passed");
  for (const auto& [rig, r] : rigs_) {
    for (const auto& [name, c] : r.checks) {
      out += fmt::format("    [{}] {}: {} of {} intervals violated, worst {:.4g} (limit {:.4g})\n",
                         rig, name, c.violations, c.evaluated, c.worst, c.limit);
    }
  }
  return out;
}

}  // namespace hil::monitor
