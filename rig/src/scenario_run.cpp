#include "hil/rig/scenario_run.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "hil/rt/config_error.hpp"
#include "hil/rt/toml_config.hpp"

namespace hil::rig {
namespace {

PlantPorts ports_of(const plant::Plant& plant) {
  PlantPorts p;
  for (const auto& s : plant.sensor_ports()) p.sensors.emplace_back(s.name);
  for (const auto& a : plant.actuator_ports()) p.actuators.emplace_back(a.name);
  for (const auto& n : plant.state_names()) p.states.emplace_back(n);
  for (const auto& n : plant.disturbance_names()) p.loads.emplace_back(n);
  p.parameters.assign(plant.parameters().begin(), plant.parameters().end());
  return p;
}

// "sensor_offset on pendulum_angle: 40 counts", for the report's timeline.
std::string describe_event(const ScenarioEvent& e) {
  std::string s(to_string(e.kind));
  if (!e.channel.empty()) s += " on " + e.channel;
  if (e.value) s += fmt::format(": {:g}", *e.value);
  if (e.kind == FaultKind::kLinkDrop) s += fmt::format(" of {}", e.of);
  if (e.direction == LinkDirection::kToDut) s += " (to the DUT)";
  if (e.direction == LinkDirection::kFromDut) s += " (from the DUT)";
  if (e.hang_up) s += " (hang-up)";
  if (e.kind == FaultKind::kDutyPrbs) s += fmt::format(", bits held {:g} s", e.hold_s);
  if (!e.description.empty()) s += " - " + e.description;
  return s;
}

}  // namespace

uint32_t ScenarioRun::trace_every(uint64_t planned_steps) const {
  if (!scenario_ || !scenario_->trace_period_s) return 1;
  const double period_s = *scenario_->trace_period_s;
  const double steps = period_s / plant_step_s_;
  const auto every = std::llround(steps);
  const auto fail = [&](const std::string& problem, const std::string& allowed) {
    throw rt::ConfigError(rt::ConfigDiagnostic{.file = scenario_->file,
                                               .key = "scenario.trace_period_s",
                                               .value = rt::config::format_number(period_s),
                                               .problem = problem,
                                               .allowed = allowed,
                                               .expected = "number",
                                               .range = allowed});
  };
  if (every < 1 || std::abs(steps - static_cast<double>(every)) > 1e-6 * steps) {
    fail(fmt::format("not a whole number of plant steps of {:g} s", plant_step_s_),
         fmt::format("a multiple of {:g} s", plant_step_s_));
  }
  const uint64_t points = planned_steps / static_cast<uint64_t>(every);
  if (points > RunTrace::kCapacity) {
    fail(fmt::format("{} points over the run; the trace holds {}", points, RunTrace::kCapacity),
         fmt::format(">= {:g} s (duration / {})",
                     static_cast<double>(planned_steps) * plant_step_s_ / RunTrace::kCapacity,
                     RunTrace::kCapacity));
  }
  return static_cast<uint32_t>(every);
}

ScenarioRun::ScenarioRun(std::optional<Scenario> scenario,
                         std::vector<CriterionSpec> default_criteria, const plant::Plant& plant,
                         const plant::JudgedQuantity& judged, link::DutLink& link,
                         bool byte_stream_link, double plant_step_s, uint64_t planned_steps)
    : scenario_(std::move(scenario)),
      inner_(link),
      judged_name_(judged.name),
      judged_unit_(judged.report_unit),
      judged_scale_(judged.report_scale),
      plant_step_s_(plant_step_s) {
  const PlantPorts ports = ports_of(plant);
  state_names_ = ports.states;
  actuator_names_ = ports.actuators;
  if (scenario_) {
    compiled_ = compile_events(*scenario_, ports, plant_step_s, byte_stream_link);
    resolve_criteria(*scenario_, ports, judged_name_, judged_unit_);
    criteria_ = scenario_->criteria;
  } else {
    criteria_ = std::move(default_criteria);
    Scenario plain;
    plain.criteria = criteria_;
    resolve_criteria(plain, ports, judged_name_, judged_unit_);
    criteria_ = plain.criteria;
  }
  timeline_ = std::make_unique<FaultTimeline>(compiled_, scenario_ ? scenario_->seed : 1);
  bool link_faults = false;
  for (const auto& e : compiled_) link_faults = link_faults || is_link_fault(e.kind);
  if (link_faults) faulty_ = std::make_unique<FaultyLink>(inner_, *timeline_);
  tracker_ = std::make_unique<CriteriaTracker>(criteria_, judged_scale_);
  trace_ = std::make_unique<RunTrace>(planned_steps, trace_every(planned_steps));
}

ScenarioHooks ScenarioRun::hooks() noexcept {
  ScenarioHooks h;
  h.timeline = compiled_.empty() ? nullptr : timeline_.get();
  h.link = faulty_.get();
  h.criteria = tracker_.get();
  h.trace = trace_.get();
  return h;
}

std::string ScenarioRun::prepare_link_cut(const std::string& dut_path, bool pty) {
  const bool cuts = std::any_of(compiled_.begin(), compiled_.end(),
                                [](const FaultEvent& e) { return e.hang_up; });
  if (!cuts) return dut_path;
  const std::string problem =
      pty ? pty_hangup_problem(dut_path) : "the rig hangs up only a pty it owns";
  if (!problem.empty()) {
    link_cut_ = "frames discarded only: " + problem;
    spdlog::warn("link_down hang_up: not hung up ({}); its frames are discarded", problem);
    return dut_path;
  }
  hangup_ = std::make_unique<PtyHangup>(dut_path);
  faulty_->attach_cut(hangup_.get());
  link_cut_ = "pty hang-up (TIOCVHANGUP), frames discarded";
  spdlog::info("link_down hang_up: the DUT opens {}, a link to the pty", hangup_->dut_path());
  return hangup_->dut_path();
}

void ScenarioRun::add_to_report(nlohmann::json& report, const RigLoopResults& r) const {
  if (scenario_) {
    report["scenario"] = {{"name", scenario_->name},
                          {"file", scenario_->file},
                          {"description", scenario_->description},
                          {"seed", scenario_->seed}};
  }
  RunFigures f;
  f.plant_time_s = r.plant_time_s;
  f.dut_latency_count = r.dut_latency.count();
  f.dut_latency_p99_ms = static_cast<double>(r.dut_latency.percentile_ns(0.99)) / 1e6;
  f.dut_period_count = r.dut_period.count();
  f.dut_period_p01_ms = static_cast<double>(r.dut_period.percentile_ns(0.01)) / 1e6;
  f.dut_period_p99_ms = static_cast<double>(r.dut_period.percentile_ns(0.99)) / 1e6;
  f.actuator_frames = r.actuator_frames;
  f.actuator_frames_lost = r.actuator_frames_lost;
  f.frames_bad = report["link"]["frames_bad"].get<uint64_t>();
  f.overruns = report["loop"]["overruns"].get<uint64_t>();
  report["criteria"] =
      judge_criteria(criteria_, *tracker_, f, judged_name_, judged_unit_, state_names_);
  report["real_time"] = {{"plant_steps", tracker_->plant_steps()},
                         {"cycles", tracker_->releases()},
                         {"late_cycles", tracker_->late_cycles()},
                         {"late_fraction", tracker_->late_fraction()},
                         {"late_cycle_ms", static_cast<double>(kLateCycleNs) / 1e6},
                         {"max_late_fraction", kMaxLateCycleFractionForJudging},
                         {"kept", tracker_->kept_real_time()}};
  nlohmann::json timeline = nlohmann::json::array();
  for (std::size_t i = 0; i < compiled_.size(); ++i) {
    const FaultEvent& e = compiled_[i];
    const bool open = e.end_step == std::numeric_limits<int64_t>::max();
    timeline.push_back(
        {{"time_s", static_cast<double>(e.start_step) * plant_step_s_},
         {"end_time_s", open ? -1.0 : static_cast<double>(e.end_step) * plant_step_s_},
         {"kind", to_string(e.kind)},
         {"target", scenario_->events[i].channel},
         {"description", describe_event(scenario_->events[i])}});
  }
  report["timeline"] = timeline;
  if (faulty_) {
    const InjectedLinkFaults& in = faulty_->injected();
    report["injected_link_faults"] = {
        {"dropped_to_dut", in.dropped_to_dut}, {"dropped_from_dut", in.dropped_from_dut},
        {"delayed_to_dut", in.delayed_to_dut}, {"delayed_from_dut", in.delayed_from_dut},
        {"duplicated", in.duplicated},         {"reordered", in.reordered},
        {"corrupted", in.corrupted},           {"garbage_bytes", in.garbage_bytes},
        {"down_to_dut", in.down_to_dut},       {"down_from_dut", in.down_from_dut},
        {"delay_overflow", in.delay_overflow}, {"cuts", in.cuts}};
    if (!link_cut_.empty()) report["injected_link_faults"]["link_cut"] = link_cut_;
    if (hangup_) {
      report["injected_link_faults"]["hangups"] = hangup_->hangups();
      report["injected_link_faults"]["hangup_failures"] = hangup_->failures();
    }
  }
  report["trace"] =
      trace_->to_json(judged_name_, judged_unit_, judged_scale_, actuator_names_, state_names_);
}

}  // namespace hil::rig
