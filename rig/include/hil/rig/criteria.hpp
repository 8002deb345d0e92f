#pragma once
// What a run must show to pass (a scenario's [[criterion]] tables, or the plant's defaults) and
// the loop-side tracker that measures it at every plant step: the figure, and the plant time of
// the first violation. Judged after the run by judge_criteria() (not RT).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hil::rig {

enum class CriterionKind : uint8_t {
  kSettle,      // |q| <= limit from from_s to the end
  kBound,       // |q| <= limit from from_s (default 0: the whole run) to the end
  kEndState,    // |q| <= limit at the end
  kMustFall,    // |q| >= limit at some time (a negative test: the plant must be lost)
  kMustTrip,    // every duty |d| <= 1e-3 for hold_s before the end (the DUT switched off)
  kDutLatency,  // DUT response time p99 <= limit ms
  kDutPeriod,   // DUT period p1 and p99 within nominal_ms +- limit ms
  kFrameLoss,   // actuator frames lost (dut_seq gaps) / (received + lost) <= limit
  kLinkErrors,  // frames the rig could not decode <= limit (the rig injects none into its input)
  kOverruns,    // loop overruns <= limit (judges the host: only when a scenario asks)
  kCount
};

const char* to_string(CriterionKind kind) noexcept;

struct CriterionSpec {
  CriterionKind kind = CriterionKind::kSettle;
  std::string name;         // unique in the scenario (default: the kind)
  std::string description;  // a sentence for the reports (filled by describe_criteria)
  // The quantity of settle/bound/end_state/must_fall: "" = the plant's judged quantity (in its
  // report unit, deg), else a state name ("x_m") in that state's unit.
  std::string quantity;
  int state_index = -1;   // resolved from `quantity`; -1 = the judged quantity
  double limit = 0;       // in the criterion's unit (see CriterionKind)
  double from_s = 0;      // settle, bound
  double hold_s = 0.5;    // must_trip
  double nominal_ms = 0;  // dut_period
};

// The unit the criterion's figures are in, given the judged quantity's unit.
std::string criterion_unit(const CriterionSpec& c, const std::string& judged_unit);

// RT side: per plant step and per DUT answer. Fixed storage, no allocation.
class CriteriaTracker {
 public:
  static constexpr std::size_t kMax = 16;
  struct Slot {
    CriterionKind kind = CriterionKind::kSettle;
    int state_index = -1;
    double limit_internal = 0;  // limit in the quantity's internal unit (rad for deg)
    double from_s = 0, hold_s = 0, nominal_ns = 0, limit_ns = 0;
    double measured_internal = 0;  // max |q| (settle over the window, bound), |q| at the end...
    double first_violation_s = -1;
    double event_s = -1;   // must_fall: when it fell; must_trip: start of the last off stretch
    bool reached = false;  // settle: the window began; must_fall: it fell
  };

  CriteriaTracker() = default;
  // judged_scale: report unit per internal unit of the judged quantity (deg per rad).
  CriteriaTracker(const std::vector<CriterionSpec>& specs, double judged_scale);

  // RT-safe. After each plant step: the judged value, the state and the DUT's duties.
  void on_plant_step(double t_s, double judged, const double* state, std::size_t state_count,
                     const double* duty, std::size_t duty_count) noexcept;
  void on_dut_latency(double t_s, int64_t latency_ns) noexcept;
  void on_dut_period(double t_s, int64_t period_ns) noexcept;
  void on_frames_lost(double t_s) noexcept { note_first(CriterionKind::kFrameLoss, t_s); }
  void on_link_error(double t_s) noexcept { note_first(CriterionKind::kLinkErrors, t_s); }
  // After each plant step: this cycle's wake-up latency, and the loop's overruns and skipped
  // periods so far (from the loop's start). Sets the overruns criterion's first violation where
  // the count crosses its limit, and counts the late cycles while the plant ran: woken
  // kLateCycleNs or more after their release, or never run (skipped).
  void on_loop_cycle(double t_s, int64_t wakeup_latency_ns, uint64_t overruns_total,
                     uint64_t skipped_total) noexcept;

  // While the plant ran: the loop's releases (its steps and the periods it skipped), and the
  // late ones among them (woken late, or skipped).
  uint64_t plant_steps() const noexcept { return plant_steps_; }
  uint64_t releases() const noexcept { return plant_steps_ + skipped_; }
  uint64_t late_cycles() const noexcept { return late_woken_ + skipped_; }
  double late_fraction() const noexcept {
    return releases() > 0 ? static_cast<double>(late_cycles()) / static_cast<double>(releases())
                          : 0.0;
  }
  // Whether the rig kept real time (kMaxLateCycleFractionForJudging, below).
  bool kept_real_time() const noexcept;

  std::size_t size() const noexcept { return count_; }
  const Slot& slot(std::size_t i) const noexcept { return slots_[i]; }
  double judged_scale() const noexcept { return judged_scale_; }

 private:
  void note_first(CriterionKind kind, double t_s) noexcept;
  std::array<Slot, kMax> slots_{};
  std::size_t count_ = 0;
  double judged_scale_ = 1;
  bool duty_off_ = false;
  double duty_off_since_s_ = -1;
  uint64_t plant_steps_ = 0;
  uint64_t late_woken_ = 0, skipped_ = 0;
  int64_t skipped_before_ = -1;  // the loop's skipped periods at the previous plant step
};

// The rig judges the plant and the DUT's timing only when it kept real time. A cycle is late
// when it woke 1 ms or more after its release (a fifth of the reference firmware's 5 ms period:
// the DUT's sample of the plant was that stale) or never ran. With more late cycles than 1 % of
// the cycles while the plant ran, the closed loop the DUT saw was not the one the scenario
// describes (the plant stalled and caught up), so a pass would be as unfounded as a fail. An
// overrun alone (a cycle that ended after the next release, at 10 kHz 100 us) is not late: on the
// 2-vCPU development VM a 5 s run had 153 overruns and 33 late cycles of 50000; under strace every
// cycle was late (docs/scenarios.md "When the rig does not judge").
inline constexpr int64_t kLateCycleNs = 1'000'000;
inline constexpr double kMaxLateCycleFractionForJudging = 0.01;

// The run's figures a post-run criterion needs (from the rig's report).
struct RunFigures {
  double plant_time_s = 0;
  double dut_latency_p99_ms = 0;
  uint64_t dut_latency_count = 0;
  double dut_period_p01_ms = 0, dut_period_p99_ms = 0;
  uint64_t dut_period_count = 0;
  uint64_t actuator_frames = 0, actuator_frames_lost = 0;
  uint64_t frames_bad = 0;
  uint64_t overruns = 0;
};

// One JSON object per criterion, as docs/scenarios.md describes: name, kind, description,
// judged, passed, measured, limit, unit, first_violation_s, message.
nlohmann::json judge_criteria(const std::vector<CriterionSpec>& specs,
                              const CriteriaTracker& tracker, const RunFigures& figures,
                              const std::string& judged_name, const std::string& judged_unit,
                              const std::vector<std::string>& state_names);

}  // namespace hil::rig
