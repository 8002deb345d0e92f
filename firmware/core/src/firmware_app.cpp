#include "hil/fw/firmware_app.hpp"

#include <array>

#include "hil/link/frame_visit.hpp"

namespace hil::fw {

void FirmwareApp::on_bytes(std::span<const uint8_t> bytes, uint32_t now_ms) noexcept {
  decoder_.feed(bytes, [&](const link::Frame& frame) {
    last_rig_frame_ms_ = now_ms;
    if (!rig_present_ && ever_heard_rig_) ++counters_.rig_back;
    rig_present_ = ever_heard_rig_ = true;
    link::visit_frame(frame, link::Overloaded{
                                 [&](const link::SensorFrame& s) { on_sensor(s); },
                                 [](const link::ActuatorFrame&) {},  // another DUT's: ignored
                                 [&](const link::Heartbeat& hb) { on_heartbeat(hb); },
                             });
  });
}

void FirmwareApp::on_sensor(const link::SensorFrame& s) noexcept {
  if (unused_sensor_) ++counters_.superseded;
  unused_sensor_ = true;
  periods_without_sensor_ = 0;
  controller_.on_sensor(s.seq, std::span<const int32_t>(s.counts.data(), s.channel_count));
  if (cfg_.sensor_trigger && controller_.has_sensor()) send_actuator();
}

// docs/protocol.md section 5.3: our own role means a loopback; the rig's uptime going backwards
// means it restarted (the controller carries on with the frames it gets).
void FirmwareApp::on_heartbeat(const link::Heartbeat& hb) noexcept {
  if (hb.role == link::Role::kDut) {
    ++counters_.looped_back;
    return;
  }
  const auto back = static_cast<int32_t>(rig_uptime_ms_ - hb.uptime_ms);
  if (have_rig_uptime_ && back > kRigRestartToleranceMs) ++counters_.rig_restarts;
  have_rig_uptime_ = true;
  rig_uptime_ms_ = hb.uptime_ms;
}

void FirmwareApp::on_control_tick(uint32_t /*now_ms*/) noexcept {
  if (cfg_.sensor_trigger) return;
  if (!unused_sensor_ && controller_.has_sensor() &&
      ++periods_without_sensor_ >= cfg_.stale_sensor_periods) {
    // The frames stopped: no answer from old codes, and a fresh estimator when they come again.
    controller_.reset();
    ++counters_.stale_sensor;
    return;
  }
  if (controller_.has_sensor()) send_actuator();
}

void FirmwareApp::send_actuator() noexcept {
  link::ActuatorFrame a;
  a.dut_seq = dut_seq_++;
  std::array<double, link::kMaxChannels> duty{};
  const std::size_t n = controller_.compute(duty);
  a.sensor_seq = controller_.sensor_seq_used();
  a.channel_count = static_cast<uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) a.duty_q15[i] = link::duty_to_q15(duty[i]);
  unused_sensor_ = false;
  ++counters_.actuator_frames;
  send(a);
}

void FirmwareApp::poll(uint32_t now_ms) noexcept {
  if (static_cast<int32_t>(now_ms - next_heartbeat_ms_) >= 0) {
    link::Heartbeat hb;
    hb.role = link::Role::kDut;
    hb.seq = hb_seq_++;
    hb.uptime_ms = now_ms;
    hb.plant_id = cfg_.plant_id;
    hb.port_table_hash = cfg_.port_table_hash;
    ++counters_.heartbeats;
    send(hb);
    next_heartbeat_ms_ = now_ms + cfg_.heartbeat_period_ms;
  }
  if (rig_present_ && now_ms - last_rig_frame_ms_ > cfg_.rig_timeout_ms) {
    rig_present_ = false;
    ++counters_.rig_lost;
    controller_.reset();
    unused_sensor_ = false;
  }
}

void FirmwareApp::send(const link::Frame& frame) noexcept {
  std::array<uint8_t, link::kMaxEncodedFrameSize> wire{};
  const std::size_t n = link::encode_frame(frame, wire);
  if (n == 0 || !sink_.write(std::span<const uint8_t>(wire.data(), n))) ++counters_.sink_full;
}

}  // namespace hil::fw
