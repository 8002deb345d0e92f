#include "hil/rig/rig_loop.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

#include "hil/link/frame_visit.hpp"
#include "hil/link/frames.hpp"
#include "hil/rt/clock.hpp"

namespace hil::rig {

RigLoop::RigLoop(const RigLoopConfig& config, plant::Plant& plant, link::DutLink& link,
                 TelemetryQueue& telemetry, EventQueue& events, rt::Clock clock)
    : rt::CyclicExecutor(static_cast<int64_t>(std::llround(config.plant_step_s * 1e9)), clock),
      cfg_(config),
      plant_(plant),
      link_(link),
      telemetry_(telemetry),
      events_(events),
      clock_(clock) {
  const auto every = [&](int64_t period_ns) {
    return static_cast<uint32_t>(std::max<int64_t>(1, period_ns / base_period_ns()));
  };
  // Phases spread the slower tasks over different cycles so no cycle carries them all.
  add({"plant", 1, 0}, rt::TaskFn::bind<&RigLoop::plant_task>(this));
  add({"sensor", cfg_.sensor_divider, 0}, rt::TaskFn::bind<&RigLoop::sensor_task>(this));
  add({"telemetry", cfg_.telemetry_divider, cfg_.telemetry_divider > 1 ? 1u : 0u},
      rt::TaskFn::bind<&RigLoop::telemetry_task>(this));
  const uint32_t hb = every(cfg_.heartbeat_period_ns);
  add({"heartbeat", hb, hb > 2 ? 2u : 0u}, rt::TaskFn::bind<&RigLoop::heartbeat_task>(this));
  const uint32_t st = every(cfg_.stats_period_ns);
  add({"stats", st, st > 3 ? 3u : 0u}, rt::TaskFn::bind<&RigLoop::stats_task>(this));
}

void RigLoop::on_start() {
  start_ns_ = clock_.now_ns();
  results_.plant_started = cfg_.wait_for_dut_ns <= 0;
  if (results_.plant_started) {
    emit(RigEventKind::kPlantStarted, start_ns_);
    started_flag_.store(true, std::memory_order_release);
  }
}

void RigLoop::emit(RigEventKind kind, int64_t now_ns, int64_t value) noexcept {
  events_.try_push(RigEvent{kind, now_ns, plant_.time_s(), value});
}

void RigLoop::on_frame(const link::Frame& frame, int64_t rx_time_ns) noexcept {
  const int64_t now_ns = rx_time_ns;
  // One handler per frame type; only an actuator frame goes on below.
  using ActuatorPtr = const link::ActuatorFrame*;
  const ActuatorPtr a = link::visit_frame(
      frame, link::Overloaded{
                 [](const link::ActuatorFrame& f) -> ActuatorPtr { return &f; },
                 [this, now_ns](const link::Heartbeat& hb) -> ActuatorPtr {
                   on_dut_heartbeat(hb, now_ns);
                   return nullptr;
                 },
                 // Only the rig sends these: one arriving is the rig's own (a looped-back link)
                 // or another rig's; the role-0 heartbeats that come with it raise the event.
                 [this](const link::SensorFrame&) -> ActuatorPtr {
                   ++results_.sensor_frames_received;
                   return nullptr;
                 },
             });
  if (a == nullptr) return;
  dut_heard_ = true;
  if (dut_refused_) {
    ++results_.refused_actuator_frames;  // neither applied nor counted as the DUT being alive
    return;
  }
  ++results_.actuator_frames;
  const std::size_t n = std::min<std::size_t>(a->channel_count, plant_.actuator_count());
  for (std::size_t i = 0; i < n; ++i) duty_[i] = link::duty_from_q15(a->duty_q15[i]);
  if (n < plant_.actuator_count()) {
    ++results_.short_actuator_frames;
    for (std::size_t i = n; i < plant_.actuator_count(); ++i) duty_[i] = 0.0;
  }
  // Lost actuator frames: forward jumps of dut_seq (a jump backwards is a restarted DUT).
  if (have_dut_seq_) {
    const uint32_t d = a->dut_seq - last_dut_seq_;
    if (d > 1 && d < (1u << 31)) {
      results_.actuator_frames_lost += d - 1;
      if (scenario_.criteria != nullptr) scenario_.criteria->on_frames_lost(plant_.time_s());
    }
  }
  have_dut_seq_ = true;
  last_dut_seq_ = a->dut_seq;
  // The DUT's control period: time between consecutive actuator frames (rig receive times).
  if (results_.actuator_frames > 1) {
    interval_dut_period_.record(now_ns - last_actuator_ns_);
    results_.dut_period.record(now_ns - last_actuator_ns_);
    if (scenario_.criteria != nullptr && results_.plant_started)
      scenario_.criteria->on_dut_period(plant_.time_s(), now_ns - last_actuator_ns_);
  }
  const SentFrame& sent = sent_[a->sensor_seq % sent_.size()];
  if (sent.sent_ns >= 0 && sent.seq == a->sensor_seq) {
    last_dut_latency_ns_ = now_ns - sent.sent_ns;
    results_.dut_latency.record(last_dut_latency_ns_);
    interval_dut_latency_.record(last_dut_latency_ns_);
    if (scenario_.criteria != nullptr)
      scenario_.criteria->on_dut_latency(plant_.time_s(), last_dut_latency_ns_);
    // Computed from a sensor frame older than the silence timeout: a DUT working off a backlog.
    if (last_dut_latency_ns_ > cfg_.dut_timeout_ns) ++results_.stale_answers;
  } else {
    ++results_.unmatched_actuator_frames;  // answers a frame we never sent, or one too old
  }
  if (results_.actuator_frames == 1) emit(RigEventKind::kDutFirstFrame, now_ns);
  if (!dut_alive_ && results_.actuator_frames > 1) {
    emit(RigEventKind::kDutBack, now_ns, now_ns - last_actuator_ns_);
  }
  dut_alive_ = true;
  last_actuator_ns_ = now_ns;
  if (!results_.plant_started) {
    results_.plant_started = true;
    started_flag_.store(true, std::memory_order_release);
    emit(RigEventKind::kPlantStarted, now_ns);
  }
}

void RigLoop::plant_task(const rt::CycleInfo& info) noexcept {
  const int64_t now = info.woke_ns;
  cycle_woke_ns_ = now;
  window_latency_max_ns_ = std::max(window_latency_max_ns_, info.latency_ns);
  last_latency_ns_ = info.latency_ns;
  wakeup_interval_.record(info.latency_ns);
  // The plant step this cycle integrates: the scenario's timeline is in these steps.
  const auto step_index = static_cast<int64_t>(results_.plant_steps);
  if (scenario_.link != nullptr) scenario_.link->set_step(step_index, now);

  link_.receive(*this);

  const bool up = link_.state() == link::LinkState::kUp;
  if (up != link_up_) {
    emit(up ? RigEventKind::kLinkUp : RigEventKind::kLinkDown, now);
    link_up_ = up;
  }
  if (dut_alive_ && now - last_actuator_ns_ > cfg_.dut_timeout_ns) {
    dut_alive_ = false;
    emit(RigEventKind::kDutSilent, now, now - last_actuator_ns_);
    if (cfg_.zero_duty_when_silent) duty_.fill(0.0);
  }
  if (!results_.plant_started && now - start_ns_ > cfg_.wait_for_dut_ns) {
    results_.plant_started = true;
    started_flag_.store(true, std::memory_order_release);
    emit(RigEventKind::kDutWaitTimedOut, now);
    emit(RigEventKind::kPlantStarted, now);
  }

  // Before the plant starts, the rig still sends sensor frames (the DUT sees a frozen plant; at
  // most every unheard_sensor_period_ns until the DUT is first heard: sensor_task).
  bool step = results_.plant_started;
  if (cfg_.max_plant_steps > 0 && results_.plant_steps >= cfg_.max_plant_steps) step = false;
  // What the plant receives: the DUT's duty through the scenario's actuator faults (the delay
  // line advances with each plant step only).
  std::array<double, monitor::kMaxActuators> applied = duty_;
  const std::span<double> applied_span(applied.data(), plant_.actuator_count());
  if (step && scenario_.timeline != nullptr) {
    scenario_.timeline->apply_actuators(step_index, applied_span);
    // The scenario's disturbances (external loads), held over the step like the duties.
    std::array<double, FaultTimeline::kMaxChannels> loads{};
    const std::size_t n = std::min(plant_.disturbance_names().size(), loads.size());
    if (scenario_.timeline->apply_loads(step_index, std::span<double>(loads.data(), n)))
      plant_.set_disturbances(std::span<const double>(loads.data(), n));
    // And its parameter changes (a battery sag, more friction, a payload).
    std::array<double, FaultTimeline::kMaxChannels> values{};
    const std::size_t m = std::min(plant_.parameters().size(), values.size());
    if (scenario_.timeline->apply_parameters(step_index, std::span<double>(values.data(), m)))
      plant_.set_parameters(std::span<const double>(values.data(), m));
  }
  plant_.set_actuators(applied_span);
  if (step) {
    plant_.step(cfg_.plant_step_s);
    ++results_.plant_steps;
    if (cfg_.max_plant_steps > 0 && results_.plant_steps >= cfg_.max_plant_steps) {
      finished_flag_.store(true, std::memory_order_release);
    }
  }
  results_.plant_time_s = plant_.time_s();
  // Evaluated once per cycle: the verdict's figures and the scenario's criteria and trace.
  const double judged = cfg_.judged != nullptr ? cfg_.judged(plant_) : 0.0;
  if (step) scenario_after_step(step_index, now, info.latency_ns, judged, applied_span);

  if (results_.plant_started && cfg_.judged != nullptr) {
    const double angle = std::abs(judged);
    results_.max_abs_angle_rad = std::max(results_.max_abs_angle_rad, angle);
    if (angle > cfg_.judged_threshold) results_.last_time_above_threshold_s = plant_.time_s();
    if (plant_.time_s() >= cfg_.settle_window_start_s) {
      results_.max_abs_angle_window_rad = std::max(results_.max_abs_angle_window_rad, angle);
    }
  }
  if (results_.plant_started) {
    for (std::size_t i = 0; i < cfg_.reported.size() && cfg_.reported[i] != nullptr; ++i) {
      results_.reported_max_abs[i] =
          std::max(results_.reported_max_abs[i], std::abs(cfg_.reported[i](plant_)));
    }
  }
  window_exec_max_ns_ = std::max(window_exec_max_ns_, clock_.now_ns() - now);
}

void RigLoop::scenario_after_step(int64_t step, int64_t now_ns, int64_t wakeup_latency_ns,
                                  double judged, std::span<const double> applied) noexcept {
  if (scenario_.timeline != nullptr) {
    const auto events = scenario_.timeline->events();
    for (std::size_t i = 0; i < events.size(); ++i) {
      const auto packed =
          pack_value(static_cast<uint32_t>(events[i].kind), static_cast<uint32_t>(i));
      if (events[i].start_step == step) emit(RigEventKind::kFaultStart, now_ns, packed);
      if (events[i].end_step == step + 1) emit(RigEventKind::kFaultEnd, now_ns, packed);
    }
  }
  const double t = plant_.time_s();
  const auto x = plant_.state();
  if (scenario_.criteria != nullptr) {
    // The DUT's own duties (not the faulted ones): must_trip asks whether the DUT switched off.
    scenario_.criteria->on_plant_step(t, judged, x.data(), x.size(), duty_.data(),
                                      plant_.actuator_count());
    const uint64_t bad = link_.stats().decode.errors();
    if (bad != last_frames_bad_) scenario_.criteria->on_link_error(t);
    last_frames_bad_ = bad;
    if (loop_stats_ != nullptr) {
      scenario_.criteria->on_loop_cycle(t, wakeup_latency_ns, loop_stats_->overruns,
                                        loop_stats_->skipped_periods);
    }
  }
  if (scenario_.trace != nullptr) {
    scenario_.trace->record(t, judged, applied.data(), applied.size(), x.data(), x.size());
  }
}

void RigLoop::sensor_task(const rt::CycleInfo&) noexcept {
  const int64_t now = clock_.now_ns();
  if (!dut_heard_ && !results_.plant_started) {
    if (last_unheard_sensor_ns_ >= 0 &&
        now - last_unheard_sensor_ns_ < cfg_.unheard_sensor_period_ns)
      return;
    last_unheard_sensor_ns_ = now;
  }
  link::SensorFrame s;
  s.seq = sensor_seq_++;
  s.rig_time_ns = now;
  s.channel_count = static_cast<uint8_t>(std::min(plant_.sensor_count(), link::kMaxChannels));
  plant_.read_sensors(std::span<int32_t>(s.counts.data(), s.channel_count));
  if (scenario_.timeline != nullptr) {
    scenario_.timeline->apply_sensors(static_cast<int64_t>(results_.plant_steps), plant_.time_s(),
                                      std::span<int32_t>(s.counts.data(), s.channel_count));
  }
  sent_[s.seq % sent_.size()] = SentFrame{s.seq, now};
  link_.send(s);
  ++results_.sensor_frames;
}

void RigLoop::telemetry_task(const rt::CycleInfo&) noexcept {
  window_exec_max_ns_ = std::max(window_exec_max_ns_, clock_.now_ns() - cycle_woke_ns_);
  if (telemetry_.try_push(make_sample(cycle_woke_ns_, false))) ++results_.telemetry_pushed;
  window_latency_max_ns_ = 0;
  window_exec_max_ns_ = 0;
}

// The plant check: a DUT built for another plant (or another port layout, e.g. other encoder
// resolution) is refused for as long as its heartbeats say so; one event per refusal.
void RigLoop::on_dut_heartbeat(const link::Heartbeat& hb, int64_t rx_time_ns) noexcept {
  if (hb.role == link::Role::kRig) {
    // The rig's own role: the link is looped back (or wired to another rig). Not a DUT's.
    ++results_.own_role_heartbeats;
    if (last_own_role_ns_ < 0 || rx_time_ns - last_own_role_ns_ > kLoopedBackEpisodeNs) {
      emit(RigEventKind::kLinkLoopedBack, rx_time_ns, int64_t{hb.uptime_ms} * 1'000'000);
    }
    last_own_role_ns_ = rx_time_ns;
    return;
  }
  ++results_.heartbeats_received;
  dut_heard_ = true;
  const PeerUptimeTracker::Verdict v = peers_.on_heartbeat(hb.uptime_ms, rx_time_ns);
  if (v.restarted) {
    emit(RigEventKind::kDutRestarted, rx_time_ns, pack_value(v.expected_ms, v.uptime_ms));
  }
  if (v.second_peer) {
    emit(RigEventKind::kDutSecondPeer, rx_time_ns, pack_value(v.expected_ms, v.uptime_ms));
  }
  results_.dut_uptime_sequences = peers_.sequences();
  results_.dut_plant_id = static_cast<uint8_t>(hb.plant_id);
  results_.dut_port_table_hash = hb.port_table_hash;
  const bool wrong = hb.plant_id != link::PlantId::kUndeclared &&
                     (hb.plant_id != cfg_.plant_id || hb.port_table_hash != cfg_.port_table_hash);
  if (wrong && !dut_refused_) {
    emit(RigEventKind::kDutWrongPlant, rx_time_ns,
         pack_value(static_cast<uint8_t>(hb.plant_id), hb.port_table_hash));
  }
  dut_refused_ = wrong;
}

void RigLoop::heartbeat_task(const rt::CycleInfo& info) noexcept {
  link::Heartbeat hb;
  hb.role = link::Role::kRig;
  hb.plant_id = cfg_.plant_id;
  hb.port_table_hash = cfg_.port_table_hash;
  hb.seq = heartbeat_seq_++;
  hb.uptime_ms = static_cast<uint32_t>((info.woke_ns - start_ns_) / 1'000'000);
  link_.send(hb);
}

void RigLoop::stats_task(const rt::CycleInfo& info) noexcept {
  if (loop_stats_ != nullptr) {
    if (log_ != nullptr && loop_stats_->overruns > last_overruns_) {
      log_->log(rt::LogLevel::kWarn, "loop: {} overruns in the last second (wake-up max {} us)",
                loop_stats_->overruns - last_overruns_,
                static_cast<double>(wakeup_interval_.max_ns()) / 1e3);
    }
    last_overruns_ = loop_stats_->overruns;
  }
  if (timing_ != nullptr) {
    rt::TimingSnapshot t;
    t.seq = timing_seq_++;
    t.time_ns = info.woke_ns;
    t.wakeup_interval = rt::summarize(wakeup_interval_);
    if (loop_stats_ != nullptr) {
      t.wakeup_total = rt::summarize(loop_stats_->wakeup_latency);
      t.cycles = loop_stats_->cycles;
      t.overruns = loop_stats_->overruns;
      t.skipped_periods = loop_stats_->skipped_periods;
    }
    t.task_count = static_cast<uint8_t>(task_count());
    for (std::size_t i = 0; i < task_count(); ++i) {
      auto& d = t.tasks[i];
      const auto& ts = task_stats(i);
      const char* name = task_info(i).name;
      for (std::size_t c = 0; c + 1 < d.name.size() && name[c] != '\0'; ++c) d.name[c] = name[c];
      d.exec = rt::summarize(ts.exec_time);
      d.runs = ts.runs;
      d.overruns = ts.overruns;
      d.period_min_ns = ts.period_min_ns;
      d.period_max_ns = ts.period_max_ns;
    }
    timing_->try_push(t);
  }
  wakeup_interval_.reset();
  if (link_stats_ != nullptr) {
    monitor::LinkStatisticsSample l;
    l.rig_time_ns = info.woke_ns;
    l.interval_ns = info.woke_ns - (last_stats_ns_ != 0 ? last_stats_ns_ : start_ns_);
    const auto& ls = link_.stats();
    l.frames_sent = ls.frames_sent;
    l.frames_received = ls.frames_received;
    l.frames_bad = ls.decode.errors();
    l.tx_dropped = ls.tx_dropped;
    l.hangups = ls.hangups;
    l.sensor_frames_sent = results_.sensor_frames;
    l.actuator_frames = results_.actuator_frames;
    l.actuator_frames_lost = results_.actuator_frames_lost;
    l.unmatched_actuator_frames = results_.unmatched_actuator_frames;
    l.sensor_frames_interval = results_.sensor_frames - prev_sensor_frames_;
    l.actuator_frames_interval = results_.actuator_frames - prev_actuator_frames_;
    l.actuator_lost_interval = results_.actuator_frames_lost - prev_actuator_lost_;
    l.frames_bad_interval = l.frames_bad - prev_frames_bad_;
    const auto& lat = interval_dut_latency_;
    l.dut_latency_count = lat.count();
    l.dut_latency_p50_ns = lat.percentile_ns(0.50);
    l.dut_latency_p99_ns = lat.percentile_ns(0.99);
    l.dut_latency_max_ns = lat.max_ns();
    const auto& per = interval_dut_period_;
    l.dut_period_count = per.count();
    l.dut_period_min_ns = per.min_ns();
    l.dut_period_p01_ns = per.percentile_ns(0.01);
    l.dut_period_p50_ns = per.percentile_ns(0.50);
    l.dut_period_p99_ns = per.percentile_ns(0.99);
    l.dut_period_max_ns = per.max_ns();
    l.dut_alive = dut_alive_;
    l.link_up = link_up_;
    link_stats_->try_push(l);
    prev_sensor_frames_ = results_.sensor_frames;
    prev_actuator_frames_ = results_.actuator_frames;
    prev_actuator_lost_ = results_.actuator_frames_lost;
    prev_frames_bad_ = l.frames_bad;
  }
  interval_dut_latency_.reset();
  interval_dut_period_.reset();
  last_stats_ns_ = info.woke_ns;
}

// Every channel of a frame fits a telemetry sample: the min() below only guards the arrays.
static_assert(monitor::kMaxSensors >= link::kMaxChannels &&
              monitor::kMaxActuators >= link::kMaxChannels);

monitor::TelemetrySample RigLoop::make_sample(int64_t now_ns, bool end_of_run) noexcept {
  monitor::TelemetrySample s;
  // The sequence number is taken when the sample is built, so a dropped push shows as a gap
  // downstream: nothing is hidden by the queue.
  s.seq = telemetry_seq_++;
  s.rig_time_ns = now_ns;
  s.sim_time_s = plant_.time_s();
  const auto x = plant_.state();
  s.state_count = static_cast<uint8_t>(std::min(x.size(), monitor::kMaxStates));
  std::copy_n(x.begin(), s.state_count, s.state.begin());
  s.sensor_count = static_cast<uint8_t>(std::min(plant_.sensor_count(), monitor::kMaxSensors));
  plant_.read_sensors(std::span<int32_t>(s.sensor_counts.data(), s.sensor_count));
  s.actuator_count =
      static_cast<uint8_t>(std::min(plant_.actuator_count(), monitor::kMaxActuators));
  std::copy_n(duty_.begin(), s.actuator_count, s.duty.begin());
  s.wakeup_latency_max_ns = window_latency_max_ns_;
  s.wakeup_latency_last_ns = last_latency_ns_;
  s.exec_time_max_ns = window_exec_max_ns_;
  if (loop_stats_ != nullptr) {
    s.overruns_total = loop_stats_->overruns;
    s.cycles_total = loop_stats_->cycles;
  }
  const auto& ls = link_.stats();
  s.frames_sent = ls.frames_sent;
  s.frames_received = ls.frames_received;
  s.frames_bad = ls.decode.errors();
  s.dut_latency_last_ns = last_dut_latency_ns_;
  s.dut_alive = dut_alive_;
  s.end_of_run = end_of_run;
  return s;
}

}  // namespace hil::rig
