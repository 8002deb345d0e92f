#include "telemetry_codec.hpp"

#include <algorithm>
#include <cstring>

namespace hil::monitor {

static_assert(hil_kMaxStates == kMaxStates && hil_kMaxSensors == kMaxSensors &&
                  hil_kMaxActuators == kMaxActuators,
              "monitor/idl/telemetry.idl and telemetry_sample.hpp disagree on array sizes");
static_assert(sizeof(hil_Telemetry{}.rig_name) == kMaxRigNameLength + 1,
              "monitor/idl/telemetry.idl rig_name bound differs from kMaxRigNameLength");

namespace {

template <typename T, std::size_t N>
void copy_array(const std::array<T, N>& from, T (&to)[N]) noexcept {
  std::copy(from.begin(), from.end(), to);
}

template <typename T, std::size_t N>
void copy_array(const T (&from)[N], std::array<T, N>& to) noexcept {
  std::copy(from, from + N, to.begin());
}

uint8_t clamp_count(uint8_t count, std::size_t max) noexcept {
  return static_cast<uint8_t>(std::min<std::size_t>(count, max));
}

}  // namespace

void to_dds(std::string_view rig, const TelemetrySample& in, hil_Telemetry& out) noexcept {
  const std::size_t n = std::min(rig.size(), kMaxRigNameLength);
  std::memcpy(out.rig_name, rig.data(), n);
  std::memset(out.rig_name + n, 0, sizeof(out.rig_name) - n);
  out.seq = in.seq;
  out.rig_time_ns = in.rig_time_ns;
  out.sim_time_s = in.sim_time_s;
  out.state_count = in.state_count;
  out.sensor_count = in.sensor_count;
  out.actuator_count = in.actuator_count;
  copy_array(in.state, out.state);
  copy_array(in.sensor_counts, out.sensor_counts);
  copy_array(in.duty, out.duty);
  out.wakeup_latency_max_ns = in.wakeup_latency_max_ns;
  out.wakeup_latency_last_ns = in.wakeup_latency_last_ns;
  out.exec_time_max_ns = in.exec_time_max_ns;
  out.overruns_total = in.overruns_total;
  out.cycles_total = in.cycles_total;
  out.frames_sent = in.frames_sent;
  out.frames_received = in.frames_received;
  out.frames_bad = in.frames_bad;
  out.dut_latency_last_ns = in.dut_latency_last_ns;
  out.dut_alive = in.dut_alive;
  out.end_of_run = in.end_of_run;
}

void from_dds(const hil_Telemetry& in, ReceivedTelemetry& out) noexcept {
  // The deserialiser guarantees termination of a bounded string; terminate anyway.
  std::memcpy(out.rig_name.data(), in.rig_name, out.rig_name.size());
  out.rig_name.back() = '\0';
  TelemetrySample& s = out.sample;
  s.seq = in.seq;
  s.rig_time_ns = in.rig_time_ns;
  s.sim_time_s = in.sim_time_s;
  s.state_count = clamp_count(in.state_count, kMaxStates);
  s.sensor_count = clamp_count(in.sensor_count, kMaxSensors);
  s.actuator_count = clamp_count(in.actuator_count, kMaxActuators);
  copy_array(in.state, s.state);
  copy_array(in.sensor_counts, s.sensor_counts);
  copy_array(in.duty, s.duty);
  s.wakeup_latency_max_ns = in.wakeup_latency_max_ns;
  s.wakeup_latency_last_ns = in.wakeup_latency_last_ns;
  s.exec_time_max_ns = in.exec_time_max_ns;
  s.overruns_total = in.overruns_total;
  s.cycles_total = in.cycles_total;
  s.frames_sent = in.frames_sent;
  s.frames_received = in.frames_received;
  s.frames_bad = in.frames_bad;
  s.dut_latency_last_ns = in.dut_latency_last_ns;
  s.dut_alive = in.dut_alive;
  s.end_of_run = in.end_of_run;
}

}  // namespace hil::monitor
