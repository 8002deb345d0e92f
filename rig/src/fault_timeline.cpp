#include "hil/rig/fault_timeline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hil::rig {

std::string_view to_string(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::kSensorStuck:
      return "sensor_stuck";
    case FaultKind::kSensorOffset:
      return "sensor_offset";
    case FaultKind::kSensorGain:
      return "sensor_gain";
    case FaultKind::kSensorNoise:
      return "sensor_noise";
    case FaultKind::kSensorSpike:
      return "sensor_spike";
    case FaultKind::kSensorDropout:
      return "sensor_dropout";
    case FaultKind::kEncoderLostCounts:
      return "encoder_lost_counts";
    case FaultKind::kSensorSaturation:
      return "sensor_saturation";
    case FaultKind::kSensorBiasDrift:
      return "sensor_bias_drift";
    case FaultKind::kDutyClamp:
      return "duty_clamp";
    case FaultKind::kDutyDeadZone:
      return "duty_dead_zone";
    case FaultKind::kDutyStuck:
      return "duty_stuck";
    case FaultKind::kDutyInverted:
      return "duty_inverted";
    case FaultKind::kDutyDelay:
      return "duty_delay";
    case FaultKind::kMotorDisconnected:
      return "motor_disconnected";
    case FaultKind::kDutyPrbs:
      return "duty_prbs";
    case FaultKind::kLinkDrop:
      return "link_drop";
    case FaultKind::kLinkDelay:
      return "link_delay";
    case FaultKind::kLinkCorrupt:
      return "link_corrupt";
    case FaultKind::kLinkDuplicate:
      return "link_duplicate";
    case FaultKind::kLinkReorder:
      return "link_reorder";
    case FaultKind::kLinkGarbage:
      return "link_garbage";
    case FaultKind::kLinkDown:
      return "link_down";
    case FaultKind::kLoadStep:
      return "load_step";
    case FaultKind::kLoadImpulse:
      return "load_impulse";
    case FaultKind::kParameterChange:
      return "parameter_change";
    case FaultKind::kCount:
      break;
  }
  return "?";
}

bool is_sensor_fault(FaultKind kind) noexcept {
  return kind <= FaultKind::kSensorBiasDrift;
}
bool is_actuator_fault(FaultKind kind) noexcept {
  return kind >= FaultKind::kDutyClamp && kind <= FaultKind::kDutyPrbs;
}
bool is_link_fault(FaultKind kind) noexcept {
  return kind >= FaultKind::kLinkDrop && kind <= FaultKind::kLinkDown;
}
bool is_load_event(FaultKind kind) noexcept {
  return kind == FaultKind::kLoadStep || kind == FaultKind::kLoadImpulse;
}
bool is_plant_event(FaultKind kind) noexcept {
  return is_load_event(kind) || kind == FaultKind::kParameterChange;
}

double FaultRandom::gaussian() noexcept {
  // 1 - u is in (0, 1]: the log is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

FaultTimeline::FaultTimeline(std::span<const FaultEvent> events, uint64_t seed) : random_(seed) {
  if (events.size() > kMaxEvents) {
    throw std::invalid_argument("a scenario holds at most " + std::to_string(kMaxEvents) +
                                " events, this one " + std::to_string(events.size()));
  }
  for (const FaultEvent& e : events) {
    const bool channel_ok = e.channel >= -1 && e.channel < static_cast<int>(kMaxChannels);
    if (!channel_ok) throw std::invalid_argument("fault event channel out of range");
    if (e.kind == FaultKind::kDutyDelay && (e.count == 0 || e.count >= kMaxDelayCycles)) {
      throw std::invalid_argument("duty_delay cycles out of range");
    }
    if (e.kind == FaultKind::kDutyPrbs && e.count == 0) {
      throw std::invalid_argument("duty_prbs hold of 0 plant steps");
    }
    // Each PRBS event its own nonzero start, from the scenario's seed: reproducible per run.
    prbs_[count_] = static_cast<uint16_t>(((seed + 0x9E37u * (count_ + 1)) & 0x7FFFu) | 1u);
    any_delay_ = any_delay_ || e.kind == FaultKind::kDutyDelay;
    any_load_ = any_load_ || is_load_event(e.kind);
    any_parameter_ = any_parameter_ || e.kind == FaultKind::kParameterChange;
    events_[count_++] = e;
  }
}

int32_t FaultTimeline::apply_sensor(std::size_t i, int64_t step, double t_s,
                                    int32_t code) noexcept {
  const FaultEvent& e = events_[i];
  const auto saturate = [](double v) {
    return static_cast<int32_t>(std::clamp(std::round(v), -2147483648.0, 2147483647.0));
  };
  if (!captured_set_[i]) {  // the first frame of this event
    captured_set_[i] = true;
    captured_[i] = static_cast<double>(code);
    start_time_s_[i] = t_s;
  }
  switch (e.kind) {
    case FaultKind::kSensorStuck:
      return e.has_value ? saturate(e.value) : saturate(captured_[i]);
    case FaultKind::kSensorOffset:
      return saturate(code + e.value);
    case FaultKind::kSensorGain:
      return saturate(code * e.value);
    case FaultKind::kSensorNoise:
      return saturate(code + e.value * random_.gaussian());
    case FaultKind::kSensorSpike:
      // Only in the event's first frame: captured_ holds the code, the time says which frame.
      return start_time_s_[i] == t_s ? saturate(code + e.value) : code;
    case FaultKind::kSensorDropout:
      return 0;
    case FaultKind::kEncoderLostCounts:
      return saturate(code - e.value);
    case FaultKind::kSensorSaturation:
      return static_cast<int32_t>(std::clamp<double>(code, -e.value, e.value));
    case FaultKind::kSensorBiasDrift:
      return saturate(code + e.value * (t_s - start_time_s_[i]));
    default:
      break;
  }
  (void)step;
  return code;
}

void FaultTimeline::apply_sensors(int64_t step, double t_s, std::span<int32_t> codes) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    const FaultEvent& e = events_[i];
    if (!is_sensor_fault(e.kind) || e.channel < 0 ||
        static_cast<std::size_t>(e.channel) >= codes.size())
      continue;
    // Lost counts stay lost after the event's window: the encoder's count is off for good.
    const bool lasting = e.kind == FaultKind::kEncoderLostCounts && step >= e.start_step;
    if (!active(e, step) && !lasting) continue;
    codes[static_cast<std::size_t>(e.channel)] =
        apply_sensor(i, step, t_s, codes[static_cast<std::size_t>(e.channel)]);
  }
}

void FaultTimeline::apply_actuators(int64_t step, std::span<double> duty) noexcept {
  const std::size_t n = std::min(duty.size(), kMaxChannels);
  const std::size_t now = duty_history_pos_ % kMaxDelayCycles;
  if (any_delay_) {
    for (std::size_t c = 0; c < n; ++c) duty_history_[c][now] = duty[c];
  }
  for (std::size_t i = 0; i < count_; ++i) {
    const FaultEvent& e = events_[i];
    if (!is_actuator_fault(e.kind) || !active(e, step)) continue;
    for (std::size_t c = 0; c < n; ++c) {
      if (e.channel >= 0 && static_cast<std::size_t>(e.channel) != c) continue;
      double& d = duty[c];
      switch (e.kind) {
        case FaultKind::kDutyClamp:
          d = std::clamp(d, -e.value, e.value);
          break;
        case FaultKind::kDutyDeadZone:
          d = std::abs(d) < e.value ? 0.0 : d;
          break;
        case FaultKind::kDutyStuck:
          if (!captured_set_[i]) {
            captured_set_[i] = true;
            captured_[i] = d;  // one channel's duty: a stuck event names one channel or all
          }
          d = e.has_value ? e.value : captured_[i];
          break;
        case FaultKind::kDutyInverted:
          d = -d;
          break;
        case FaultKind::kDutyDelay: {
          // Before the history is that long, the plant sees 0 (the bridge before the first duty).
          const uint64_t back = e.count;
          d = duty_history_pos_ >= back
                  ? duty_history_[c][(duty_history_pos_ - back) % kMaxDelayCycles]
                  : 0.0;
          break;
        }
        case FaultKind::kMotorDisconnected:
          d = 0.0;
          break;
        case FaultKind::kDutyPrbs:
          // The LFSR advances once per held bit, on the first channel it touches this step.
          if (c == (e.channel >= 0 ? static_cast<std::size_t>(e.channel) : 0) &&
              (step - e.start_step) % e.count == 0) {
            prbs_[i] = prbs15_next(prbs_[i]);
          }
          d += (prbs_[i] & 1u) != 0 ? e.value : -e.value;
          break;
        default:
          break;
      }
    }
  }
  ++duty_history_pos_;
}

bool FaultTimeline::apply_loads(int64_t step, std::span<double> loads) const noexcept {
  if (!any_load_) return false;
  std::fill(loads.begin(), loads.end(), 0.0);
  for (std::size_t i = 0; i < count_; ++i) {
    const FaultEvent& e = events_[i];
    if (!is_load_event(e.kind) || !active(e, step)) continue;
    if (e.channel >= 0 && static_cast<std::size_t>(e.channel) < loads.size())
      loads[static_cast<std::size_t>(e.channel)] += e.value;
  }
  return true;
}

bool FaultTimeline::apply_parameters(int64_t step, std::span<double> values) const noexcept {
  if (!any_parameter_) return false;
  std::fill(values.begin(), values.end(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < count_; ++i) {
    const FaultEvent& e = events_[i];
    if (e.kind != FaultKind::kParameterChange || !active(e, step)) continue;
    if (e.channel >= 0 && static_cast<std::size_t>(e.channel) < values.size())
      values[static_cast<std::size_t>(e.channel)] = e.value;
  }
  return true;
}

FaultTimeline::LinkFaults FaultTimeline::link_faults(int64_t step) const noexcept {
  LinkFaults f;
  for (std::size_t i = 0; i < count_; ++i) {
    const FaultEvent& e = events_[i];
    if (!is_link_fault(e.kind)) continue;
    if (e.kind == FaultKind::kLinkGarbage) {
      if (e.start_step == step) f.garbage = &e;
      continue;
    }
    if (!active(e, step)) continue;
    switch (e.kind) {
      case FaultKind::kLinkDrop:
        f.drop = &e;
        break;
      case FaultKind::kLinkDelay:
        f.delay = &e;
        break;
      case FaultKind::kLinkCorrupt:
        f.corrupt = &e;
        break;
      case FaultKind::kLinkDuplicate:
        f.duplicate = true;
        f.duplicate_dir = e.direction;
        break;
      case FaultKind::kLinkReorder:
        f.reorder = true;
        f.reorder_dir = e.direction;
        break;
      case FaultKind::kLinkDown:
        f.down = true;
        f.down_dir = e.direction;
        f.hang_up = f.hang_up || e.hang_up;
        break;
      default:
        break;
    }
  }
  return f;
}

}  // namespace hil::rig
