#pragma once
// A run's scenario on the rig: the compiled fault timeline, the faulty link around the real one,
// the criteria tracker and the trace, built at set-up from a Scenario (or, for a run without
// one, from the plant's default criteria), handed to the loop as ScenarioHooks, and turned into
// the report's "scenario", "criteria", "timeline" and "trace" keys after the run.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/link/dut_link.hpp"
#include "hil/plant/plant.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rig/criteria.hpp"
#include "hil/rig/fault_timeline.hpp"
#include "hil/rig/faulty_link.hpp"
#include "hil/rig/pty_hangup.hpp"
#include "hil/rig/rig_loop.hpp"
#include "hil/rig/run_trace.hpp"
#include "hil/rig/scenario.hpp"

namespace hil::rig {

class ScenarioRun {
 public:
  // `scenario` empty: a plain run, judged on `default_criteria`. Throws rt::ConfigError for an
  // event or criterion the plant or link cannot take (nothing has run yet).
  ScenarioRun(std::optional<Scenario> scenario, std::vector<CriterionSpec> default_criteria,
              const plant::Plant& plant, const plant::JudgedQuantity& judged, link::DutLink& link,
              bool byte_stream_link, double plant_step_s, uint64_t planned_steps);

  // The link the loop must use: the faulty link when the timeline has link faults.
  link::DutLink& link() noexcept {
    return faulty_ ? static_cast<link::DutLink&>(*faulty_) : inner_;
  }
  ScenarioHooks hooks() noexcept;
  // Set-up, before the DUT starts: link_down events with hang_up hang the pty up (PtyHangup).
  // Returns the path the DUT must open: the hang-up's rig-owned symlink to `dut_path`, or
  // `dut_path` itself when no event hangs up, or when the link is not a pty or the hang-up is not
  // permitted (the cut is then only the discarded frames; a warning and the report's link_cut say
  // why: a suite written for a pty still runs against a board).
  std::string prepare_link_cut(const std::string& dut_path, bool pty);
  bool has_scenario() const noexcept { return scenario_.has_value(); }
  const std::vector<CriterionSpec>& criteria() const noexcept { return criteria_; }

  // After the run (the loop thread joined): adds scenario, criteria, timeline and trace.
  void add_to_report(nlohmann::json& report, const RigLoopResults& results) const;

 private:
  // The trace's decimation for scenario.trace_period_s (1 without it); throws rt::ConfigError
  // when the period is not a whole number of plant steps or the trace cannot hold the run.
  uint32_t trace_every(uint64_t planned_steps) const;

  std::optional<Scenario> scenario_;
  std::vector<CriterionSpec> criteria_;
  std::vector<FaultEvent> compiled_;
  link::DutLink& inner_;
  std::unique_ptr<FaultTimeline> timeline_;
  std::unique_ptr<FaultyLink> faulty_;
  std::unique_ptr<PtyHangup> hangup_;
  std::string link_cut_;  // how link_down cuts the link, for the report
  std::unique_ptr<CriteriaTracker> tracker_;
  std::unique_ptr<RunTrace> trace_;
  std::string judged_name_, judged_unit_;
  double judged_scale_ = 1, plant_step_s_ = 0;
  std::vector<std::string> state_names_, actuator_names_;
};

}  // namespace hil::rig
