#include "hil/rig/rig_loop.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

#include "hil/rt/clock.hpp"

namespace hil::rig {

RigLoop::RigLoop(const RigLoopConfig& config, plant::Plant& plant, link::FramedLink& link,
                 TelemetryQueue& telemetry, EventQueue& events)
    : cfg_(config), plant_(plant), link_(link), telemetry_(telemetry), events_(events) {}

void RigLoop::on_start() {
  start_ns_ = rt::monotonic_ns();
  next_heartbeat_ns_ = start_ns_;
  results_.plant_started = cfg_.wait_for_dut_ns <= 0;
  if (results_.plant_started) {
    emit(RigEventKind::kPlantStarted, start_ns_);
    started_flag_.store(true, std::memory_order_release);
  }
}

void RigLoop::emit(RigEventKind kind, int64_t now_ns, int64_t value) noexcept {
  events_.try_push(RigEvent{kind, now_ns, plant_.time_s(), value});
}

void RigLoop::on_frame(const link::Frame& frame, int64_t now_ns) noexcept {
  if (const auto* a = std::get_if<link::ActuatorFrame>(&frame)) {
    ++results_.actuator_frames;
    const std::size_t n = std::min<std::size_t>(a->channel_count, plant_.actuator_count());
    for (std::size_t i = 0; i < n; ++i) duty_[i] = link::duty_from_q15(a->duty_q15[i]);
    const SentFrame& sent = sent_[a->sensor_seq % sent_.size()];
    if (sent.sent_ns >= 0 && sent.seq == a->sensor_seq) {
      last_dut_latency_ns_ = now_ns - sent.sent_ns;
      results_.dut_latency.record(last_dut_latency_ns_);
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
  } else if (std::holds_alternative<link::Heartbeat>(frame)) {
    ++results_.heartbeats_received;
  }
  // Sensor frames from the DUT side make no sense; the codec counts them as received frames.
}

void RigLoop::send_sensor_frame(int64_t now_ns) noexcept {
  link::SensorFrame s;
  s.seq = sensor_seq_++;
  s.rig_time_ns = now_ns;
  s.channel_count = static_cast<uint8_t>(std::min(plant_.sensor_count(), link::kMaxChannels));
  plant_.read_sensors(std::span<int32_t>(s.counts.data(), s.channel_count));
  sent_[s.seq % sent_.size()] = SentFrame{s.seq, now_ns};
  link_.send(s);
  ++results_.sensor_frames;
}

void RigLoop::on_cycle(const rt::CycleInfo& info) noexcept {
  const int64_t now = info.woke_ns;
  window_latency_max_ns_ = std::max(window_latency_max_ns_, info.latency_ns);
  last_latency_ns_ = info.latency_ns;

  link_.poll([&](const link::Frame& f) { on_frame(f, rt::monotonic_ns()); });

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

  // Before the plant starts, the rig still sends sensor frames (the DUT sees a frozen plant).
  uint64_t steps = results_.plant_started ? 1 : 0;
  if (cfg_.max_plant_steps > 0) {
    steps = std::min(steps, cfg_.max_plant_steps - results_.plant_steps);
    if (results_.plant_steps + steps >= cfg_.max_plant_steps) {
      finished_flag_.store(true, std::memory_order_release);
    }
  }
  plant_.set_actuators(std::span<const double>(duty_.data(), plant_.actuator_count()));
  for (uint64_t i = 0; i < steps; ++i) plant_.step(cfg_.plant_step_s);
  results_.plant_steps += steps;
  results_.plant_time_s = plant_.time_s();

  if (results_.plant_started) {
    const double angle = std::abs(plant_.balance_angle_rad());
    results_.max_abs_angle_rad = std::max(results_.max_abs_angle_rad, angle);
    if (angle > cfg_.balance_threshold_rad) results_.last_time_above_threshold_s = plant_.time_s();
    if (plant_.time_s() >= cfg_.settle_window_start_s) {
      results_.max_abs_angle_window_rad = std::max(results_.max_abs_angle_window_rad, angle);
    }
  }

  // Rates count loop cycles (one per period, late ones included under catch-up), so a frozen
  // plant still gets its sensor frames.
  ++steps_since_sensor_;
  if (steps_since_sensor_ >= cfg_.sensor_divider) {
    steps_since_sensor_ = 0;
    send_sensor_frame(now);
  }
  if (now >= next_heartbeat_ns_) {
    link::Heartbeat hb;
    hb.role = link::Role::kRig;
    hb.seq = heartbeat_seq_++;
    hb.uptime_ms = static_cast<uint32_t>((now - start_ns_) / 1'000'000);
    link_.send(hb);
    next_heartbeat_ns_ += cfg_.heartbeat_period_ns;
  }
  ++steps_since_telemetry_;
  if (steps_since_telemetry_ >= cfg_.telemetry_divider) {
    steps_since_telemetry_ = 0;
    window_exec_max_ns_ = std::max(window_exec_max_ns_, rt::monotonic_ns() - now);
    if (telemetry_.try_push(make_sample(now, false))) ++results_.telemetry_pushed;
    window_latency_max_ns_ = 0;
    window_exec_max_ns_ = 0;
  } else {
    window_exec_max_ns_ = std::max(window_exec_max_ns_, rt::monotonic_ns() - now);
  }
}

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
  s.actuator_count = static_cast<uint8_t>(std::min(plant_.actuator_count(), monitor::kMaxActuators));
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
