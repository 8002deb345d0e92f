#include "hil/rig/criteria.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hil::rig {

const char* to_string(CriterionKind kind) noexcept {
  switch (kind) {
    case CriterionKind::kSettle:
      return "settle";
    case CriterionKind::kBound:
      return "bound";
    case CriterionKind::kEndState:
      return "end_state";
    case CriterionKind::kMustFall:
      return "must_fall";
    case CriterionKind::kMustTrip:
      return "must_trip";
    case CriterionKind::kDutLatency:
      return "dut_latency";
    case CriterionKind::kDutPeriod:
      return "dut_period";
    case CriterionKind::kFrameLoss:
      return "frame_loss";
    case CriterionKind::kLinkErrors:
      return "link_errors";
    case CriterionKind::kOverruns:
      return "overruns";
    case CriterionKind::kCount:
      break;
  }
  return "?";
}

namespace {

bool on_quantity(CriterionKind k) {
  return k == CriterionKind::kSettle || k == CriterionKind::kBound ||
         k == CriterionKind::kEndState || k == CriterionKind::kMustFall;
}

// "rad" of "theta_rad", "m_s" of "x_dot_m_s": a state's unit is the name after its quantity.
std::string state_unit(const std::string& state_name) {
  static constexpr std::array<const char*, 6> units = {"_rad_s", "_m_s", "_rad", "_m", "_A", "_V"};
  for (const char* u : units) {
    const std::string suffix = u;
    if (state_name.size() > suffix.size() &&
        state_name.compare(state_name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      std::string text = suffix.substr(1);
      std::replace(text.begin(), text.end(), '_', '/');
      return text;
    }
  }
  return "";
}

}  // namespace

std::string criterion_unit(const CriterionSpec& c, const std::string& judged_unit) {
  switch (c.kind) {
    case CriterionKind::kDutLatency:
    case CriterionKind::kDutPeriod:
      return "ms";
    case CriterionKind::kMustTrip:
      return "s";
    case CriterionKind::kFrameLoss:
      return "ratio";
    case CriterionKind::kLinkErrors:
      return "frames";
    case CriterionKind::kOverruns:
      return "cycles";
    default:
      return c.state_index < 0 ? judged_unit : state_unit(c.quantity);
  }
}

CriteriaTracker::CriteriaTracker(const std::vector<CriterionSpec>& specs, double judged_scale)
    : judged_scale_(judged_scale) {
  if (specs.size() > kMax) {
    throw std::invalid_argument(fmt::format("at most {} criteria, got {}", kMax, specs.size()));
  }
  for (const CriterionSpec& c : specs) {
    Slot& s = slots_[count_++];
    s.kind = c.kind;
    s.state_index = c.state_index;
    const bool judged = on_quantity(c.kind) && c.state_index < 0;
    s.limit_internal = judged ? c.limit / judged_scale : c.limit;
    s.from_s = c.from_s;
    s.hold_s = c.hold_s;
    s.nominal_ns = c.nominal_ms * 1e6;
    s.limit_ns = c.limit * 1e6;
  }
}

void CriteriaTracker::on_plant_step(double t_s, double judged, const double* state,
                                    std::size_t state_count, const double* duty,
                                    std::size_t duty_count) noexcept {
  ++plant_steps_;
  bool off = duty_count > 0;
  for (std::size_t i = 0; i < duty_count; ++i) off = off && std::abs(duty[i]) <= 1e-3;
  if (off && !duty_off_) duty_off_since_s_ = t_s;
  duty_off_ = off;
  for (std::size_t i = 0; i < count_; ++i) {
    Slot& s = slots_[i];
    double q = std::abs(judged);
    if (s.state_index >= 0) {
      q = static_cast<std::size_t>(s.state_index) < state_count ? std::abs(state[s.state_index])
                                                                : 0.0;
    }
    switch (s.kind) {
      case CriterionKind::kSettle:
        if (t_s < s.from_s) break;
        s.reached = true;
        s.measured_internal = std::max(s.measured_internal, q);
        if (q > s.limit_internal && s.first_violation_s < 0) s.first_violation_s = t_s;
        break;
      case CriterionKind::kBound:
        if (t_s < s.from_s) break;
        s.measured_internal = std::max(s.measured_internal, q);
        if (q > s.limit_internal && s.first_violation_s < 0) s.first_violation_s = t_s;
        break;
      case CriterionKind::kEndState:
        s.measured_internal = q;
        s.reached = true;
        break;
      case CriterionKind::kMustFall:
        s.measured_internal = std::max(s.measured_internal, q);
        if (q >= s.limit_internal && !s.reached) {
          s.reached = true;
          s.event_s = t_s;
        }
        break;
      case CriterionKind::kMustTrip:
        s.reached = duty_off_;
        s.event_s = duty_off_ ? duty_off_since_s_ : -1;
        s.measured_internal = duty_off_ ? t_s - duty_off_since_s_ : 0.0;
        break;
      default:
        break;
    }
  }
}

void CriteriaTracker::on_dut_latency(double t_s, int64_t latency_ns) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    Slot& s = slots_[i];
    if (s.kind == CriterionKind::kDutLatency && static_cast<double>(latency_ns) > s.limit_ns &&
        s.first_violation_s < 0) {
      s.first_violation_s = t_s;
    }
  }
}

void CriteriaTracker::on_dut_period(double t_s, int64_t period_ns) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    Slot& s = slots_[i];
    if (s.kind == CriterionKind::kDutPeriod &&
        std::abs(static_cast<double>(period_ns) - s.nominal_ns) > s.limit_ns &&
        s.first_violation_s < 0) {
      s.first_violation_s = t_s;
    }
  }
}

void CriteriaTracker::on_loop_cycle(double t_s, int64_t wakeup_latency_ns, uint64_t overruns_total,
                                    uint64_t skipped_total) noexcept {
  const auto skipped = static_cast<int64_t>(skipped_total);
  if (skipped_before_ >= 0) skipped_ += static_cast<uint64_t>(skipped - skipped_before_);
  skipped_before_ = skipped;
  if (wakeup_latency_ns >= kLateCycleNs) ++late_woken_;
  for (std::size_t i = 0; i < count_; ++i) {
    Slot& s = slots_[i];
    if (s.kind == CriterionKind::kOverruns &&
        static_cast<double>(overruns_total) > s.limit_internal && s.first_violation_s < 0) {
      s.first_violation_s = t_s;
    }
  }
}

bool CriteriaTracker::kept_real_time() const noexcept {
  return late_fraction() <= kMaxLateCycleFractionForJudging;
}

void CriteriaTracker::note_first(CriterionKind kind, double t_s) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    Slot& s = slots_[i];
    if (s.kind == kind && s.first_violation_s < 0) s.first_violation_s = t_s;
  }
}

namespace {

struct Judgement {
  bool judged = true, passed = false;
  double measured = 0;
  double first_violation_s = -1;
  std::string message;
};

Judgement judge_quantity(const CriterionSpec& c, const CriteriaTracker::Slot& s, double scale,
                         const RunFigures& f, const std::string& q, const std::string& unit) {
  Judgement j;
  j.measured = s.measured_internal * scale;
  j.first_violation_s = s.first_violation_s;
  switch (c.kind) {
    case CriterionKind::kSettle:
      if (!s.reached) {
        j.judged = false;
        j.message = fmt::format(
            "the run ended at t={:.3f} s, before the window at "
            "t={:.3f} s",
            f.plant_time_s, c.from_s);
        return j;
      }
      j.passed = j.measured <= c.limit;
      j.message = fmt::format("max |{}| from t={:.3f} s: {:.4g} {} {} {:.4g} {}", q, c.from_s,
                              j.measured, unit, j.passed ? "<=" : ">", c.limit, unit);
      break;
    case CriterionKind::kBound:
      j.passed = j.measured <= c.limit;
      j.message = fmt::format("max |{}|{}: {:.4g} {} {} {:.4g} {}", q,
                              c.from_s > 0 ? fmt::format(" from t={:.3f} s", c.from_s) : "",
                              j.measured, unit, j.passed ? "<=" : ">", c.limit, unit);
      break;
    case CriterionKind::kEndState:
      j.judged = s.reached;
      j.passed = j.measured <= c.limit;
      if (!j.passed) j.first_violation_s = f.plant_time_s;
      j.message =
          fmt::format("|{}| at the end (t={:.3f} s): {:.4g} {} {} {:.4g} {}", q, f.plant_time_s,
                      j.measured, unit, j.passed ? "<=" : ">", c.limit, unit);
      break;
    case CriterionKind::kMustFall:
      j.passed = s.reached;
      j.first_violation_s = s.reached ? -1 : f.plant_time_s;
      j.message = s.reached ? fmt::format("|{}| reached {:.4g} {} at t={:.3f} s (max {:.4g} {})", q,
                                          c.limit, unit, s.event_s, j.measured, unit)
                            : fmt::format(
                                  "|{}| never reached {:.4g} {} (max {:.4g} {}): the "
                                  "plant was not lost",
                                  q, c.limit, unit, j.measured, unit);
      break;
    default:
      break;
  }
  return j;
}

Judgement judge_trip(const CriterionSpec& c, const CriteriaTracker::Slot& s, const RunFigures& f) {
  Judgement j;
  j.measured = s.measured_internal;
  j.passed = s.reached && j.measured >= c.hold_s;
  if (!j.passed) j.first_violation_s = f.plant_time_s;
  j.message = j.passed ? fmt::format(
                             "every duty off from t={:.3f} s to the end ({:.3f} s >= "
                             "{:.3f} s)",
                             s.event_s, j.measured, c.hold_s)
                       : fmt::format(
                             "the duties were not off for the last {:.3f} s (off for "
                             "{:.3f} s at the end)",
                             c.hold_s, j.measured);
  return j;
}

Judgement judge_figure(const CriterionSpec& c, const CriteriaTracker::Slot& s,
                       const RunFigures& f) {
  Judgement j;
  j.first_violation_s = s.first_violation_s;
  switch (c.kind) {
    case CriterionKind::kDutLatency:
      j.judged = f.dut_latency_count > 0;
      j.measured = f.dut_latency_p99_ms;
      j.message = fmt::format("DUT response p99 {:.3f} ms over {} answers (limit {:.3f} ms)",
                              j.measured, f.dut_latency_count, c.limit);
      break;
    case CriterionKind::kDutPeriod:
      j.judged = f.dut_period_count > 1;
      j.measured = std::max(std::abs(f.dut_period_p01_ms - c.nominal_ms),
                            std::abs(f.dut_period_p99_ms - c.nominal_ms));
      j.message = fmt::format(
          "DUT period p1 {:.3f} ms, p99 {:.3f} ms: {:.3f} ms from the nominal "
          "{:.3f} ms (limit {:.3f} ms)",
          f.dut_period_p01_ms, f.dut_period_p99_ms, j.measured, c.nominal_ms, c.limit);
      break;
    case CriterionKind::kFrameLoss: {
      const uint64_t total = f.actuator_frames + f.actuator_frames_lost;
      j.judged = total > 0;
      j.measured = total > 0 ? static_cast<double>(f.actuator_frames_lost) / total : 0.0;
      j.message = fmt::format("{} of {} actuator frames lost ({:.4g}, limit {:.4g})",
                              f.actuator_frames_lost, total, j.measured, c.limit);
      break;
    }
    case CriterionKind::kLinkErrors:
      j.measured = static_cast<double>(f.frames_bad);
      j.message = fmt::format("{} frames from the DUT the rig could not decode (limit {:.0f})",
                              f.frames_bad, c.limit);
      break;
    case CriterionKind::kOverruns:
      j.measured = static_cast<double>(f.overruns);
      j.message =
          fmt::format("{} loop overruns (limit {:.0f}; this judges the host)", f.overruns, c.limit);
      break;
    default:
      break;
  }
  if (!j.judged) {
    j.message = "no samples (" + j.message + ")";
    return j;
  }
  j.passed = j.measured <= c.limit;
  if (j.passed) j.first_violation_s = -1;
  return j;
}

// Whether the criterion needs the closed loop in real time (every one but the two that judge
// the host and the link's bytes).
bool needs_real_time(CriterionKind kind) {
  return kind != CriterionKind::kOverruns && kind != CriterionKind::kLinkErrors;
}

// Empty when the loop kept real time while the plant ran; else why nothing that needs it is
// judged.
std::string overload_reason(const CriteriaTracker& t) {
  if (t.kept_real_time()) return {};
  return fmt::format(
      "the rig was overloaded ({} of its {} cycles while the plant ran woke 1 ms late or more "
      "or were skipped, {:.2f} % > {:.0f} %): the DUT did not see the plant in real time",
      t.late_cycles(), t.releases(), t.late_fraction() * 100,
      kMaxLateCycleFractionForJudging * 100);
}

}  // namespace

nlohmann::json judge_criteria(const std::vector<CriterionSpec>& specs,
                              const CriteriaTracker& tracker, const RunFigures& figures,
                              const std::string& judged_name, const std::string& judged_unit,
                              const std::vector<std::string>& state_names) {
  nlohmann::json out = nlohmann::json::array();
  const std::string overloaded = overload_reason(tracker);
  for (std::size_t i = 0; i < specs.size() && i < tracker.size(); ++i) {
    const CriterionSpec& c = specs[i];
    const CriteriaTracker::Slot& s = tracker.slot(i);
    const std::string unit = criterion_unit(c, judged_unit);
    const bool judged_q = c.state_index < 0;
    const std::string q =
        judged_q ? judged_name : state_names.at(static_cast<std::size_t>(c.state_index));
    Judgement j;
    if (on_quantity(c.kind)) {
      j = judge_quantity(c, s, judged_q ? tracker.judged_scale() : 1.0, figures, q, unit);
    } else if (c.kind == CriterionKind::kMustTrip) {
      j = judge_trip(c, s, figures);
    } else {
      j = judge_figure(c, s, figures);
    }
    if (!overloaded.empty() && needs_real_time(c.kind) && j.judged) {
      j.judged = false;
      j.message = overloaded + " (" + j.message + ")";
    }
    nlohmann::json r = {{"name", c.name},
                        {"kind", to_string(c.kind)},
                        {"quantity", on_quantity(c.kind) ? q : std::string()},
                        {"description", c.description},
                        {"judged", j.judged},
                        {"measured", j.measured},
                        {"limit", c.kind == CriterionKind::kMustTrip ? c.hold_s : c.limit},
                        {"unit", unit},
                        {"first_violation_s", j.judged && !j.passed ? j.first_violation_s : -1.0},
                        {"message", j.message}};
    r["passed"] = j.judged ? nlohmann::json(j.passed) : nlohmann::json(nullptr);
    out.push_back(r);
  }
  return out;
}

}  // namespace hil::rig
