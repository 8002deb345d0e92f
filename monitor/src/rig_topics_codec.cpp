#include "rig_topics_codec.hpp"

#include <cstring>
#include <iterator>

namespace hil::monitor {

namespace {

// Bounded strings: both sides are char[N + 1]; the copy always ends in NUL.
template <std::size_t M>
void copy_string(const std::array<char, M>& from, char (&to)[M]) noexcept {
  std::memcpy(to, from.data(), M);
  to[M - 1] = '\0';
}

template <std::size_t M>
void copy_string(const char (&from)[M], std::array<char, M>& to) noexcept {
  std::memcpy(to.data(), from, M);
  to[M - 1] = '\0';
}

}  // namespace

// The scalar members, listed once per type: the same names on both sides.
// clang-format off
#define HIL_TIMING_FIELDS(X)                                                                  \
  X(seq) X(rig_time_ns) X(interval_ns) X(cycles_total) X(overruns_total) X(overruns_interval) \
  X(skipped_periods_total) X(wakeup_p50_ns) X(wakeup_p99_ns) X(wakeup_max_ns)                 \
  X(wakeup_max_total_ns) X(telemetry_drained) X(telemetry_queue_drops)                        \
  X(telemetry_published) X(telemetry_publish_errors) X(snapshot_queue_drops)

#define HIL_LINK_FIELDS(X)                                                                       \
  X(seq) X(rig_time_ns) X(interval_ns) X(frames_sent) X(frames_received) X(frames_bad)           \
  X(tx_dropped) X(hangups) X(sensor_frames_sent) X(actuator_frames) X(actuator_frames_lost)      \
  X(unmatched_actuator_frames) X(sensor_frames_interval) X(actuator_frames_interval)             \
  X(actuator_lost_interval) X(frames_bad_interval) X(dut_latency_count) X(dut_latency_p50_ns)    \
  X(dut_latency_p99_ns) X(dut_latency_max_ns) X(dut_period_count) X(dut_period_min_ns)           \
  X(dut_period_p01_ns) X(dut_period_p50_ns) X(dut_period_p99_ns) X(dut_period_max_ns)            \
  X(dut_alive) X(link_up)

#define HIL_EVENT_FIELDS(X) X(seq) X(time_ns) X(sim_time_s) X(value) X(limit)
#define HIL_EVENT_STRINGS(X) X(rig_name) X(source) X(kind) X(check) X(text)

#define HIL_STATUS_FIELDS(X)                                                                  \
  X(seq) X(instance_id) X(rig_time_ns) X(pid) X(loop_rate_hz) X(sensor_rate_hz) X(telemetry_rate_hz)         \
  X(duration_s) X(rt_fully_granted)
#define HIL_STATUS_STRINGS(X) \
  X(rig_name) X(state) X(host) X(plant) X(link) X(link_path) X(dut_command)

// clang-format on

#define HIL_COPY(f) out.f = in.f;
#define HIL_COPY_STRING(f) copy_string(in.f, out.f);

void to_dds(const TimingStatisticsSample& in, hil_TimingStatistics& out) noexcept {
  copy_string(in.rig_name, out.rig_name);
  HIL_TIMING_FIELDS(HIL_COPY)
}
void from_dds(const hil_TimingStatistics& in, TimingStatisticsSample& out) noexcept {
  copy_string(in.rig_name, out.rig_name);
  HIL_TIMING_FIELDS(HIL_COPY)
}
void to_dds(const LinkStatisticsSample& in, hil_LinkStatistics& out) noexcept {
  copy_string(in.rig_name, out.rig_name);
  HIL_LINK_FIELDS(HIL_COPY)
}
void from_dds(const hil_LinkStatistics& in, LinkStatisticsSample& out) noexcept {
  copy_string(in.rig_name, out.rig_name);
  HIL_LINK_FIELDS(HIL_COPY)
}
void to_dds(const EventSample& in, hil_Event& out) noexcept {
  HIL_EVENT_STRINGS(HIL_COPY_STRING)
  HIL_EVENT_FIELDS(HIL_COPY)
}
void from_dds(const hil_Event& in, EventSample& out) noexcept {
  HIL_EVENT_STRINGS(HIL_COPY_STRING)
  HIL_EVENT_FIELDS(HIL_COPY)
}
void to_dds(const RigStatusSample& in, hil_RigStatus& out) noexcept {
  HIL_STATUS_STRINGS(HIL_COPY_STRING)
  HIL_STATUS_FIELDS(HIL_COPY)
}
void from_dds(const hil_RigStatus& in, RigStatusSample& out) noexcept {
  HIL_STATUS_STRINGS(HIL_COPY_STRING)
  HIL_STATUS_FIELDS(HIL_COPY)
}

// The port table: counts are copied as received (validate() checks them), the arrays whole.
#define HIL_PORT_FIELDS(X) X(kind) X(width_bits) X(sign) X(zero_code) X(scale)
#define HIL_PORT_STRINGS(X) X(name) X(unit)
#define HIL_PORT_TABLE_FIELDS(X) \
  X(seq) X(port_table_hash) X(state_count) X(sensor_count) X(actuator_count) X(judged_state)
#define HIL_PORT_TABLE_STRINGS(X) X(rig_name) X(plant)

static_assert(std::size(hil_PortTable{}.state_names) == kMaxStates &&
                  std::size(hil_PortTable{}.sensors) == kMaxSensors &&
                  std::size(hil_PortTable{}.actuators) == kMaxActuators,
              "monitor/idl/telemetry.idl PortTable and port_table.hpp disagree on array sizes");

// Cyclone holds every sample in a buffer of 4 KiB or more (kTelemetrySampleHeldBytes): stay well
// inside one. Serialized, a member takes at most its C size plus 4 bytes per string (length).
constexpr std::size_t kPortTableStrings = 2 + kMaxStates + 2 * (kMaxSensors + kMaxActuators);
static_assert(sizeof(hil_PortTable) + 4 * kPortTableStrings < 3 * 1024,
              "hil_ports sample would approach Cyclone's 4 KiB sample buffer");
static_assert(sizeof(hil_Telemetry) + 4 < 1024, "hil_telemetry sample grew beyond 1 KiB");

namespace {
template <class In, class Out>
void copy_port(const In& in, Out& out) noexcept {
  HIL_PORT_STRINGS(HIL_COPY_STRING)
  HIL_PORT_FIELDS(HIL_COPY)
}
template <class In, class Out>
void copy_port_table(const In& in, Out& out) noexcept {
  HIL_PORT_TABLE_STRINGS(HIL_COPY_STRING)
  HIL_PORT_TABLE_FIELDS(HIL_COPY)
  for (std::size_t i = 0; i < kMaxStates; ++i) copy_string(in.state_names[i], out.state_names[i]);
  for (std::size_t i = 0; i < kMaxSensors; ++i) copy_port(in.sensors[i], out.sensors[i]);
  for (std::size_t i = 0; i < kMaxActuators; ++i) copy_port(in.actuators[i], out.actuators[i]);
}
}  // namespace

void to_dds(const PortTableSample& in, hil_PortTable& out) noexcept {
  copy_port_table(in, out);
}
void from_dds(const hil_PortTable& in, PortTableSample& out) noexcept {
  copy_port_table(in, out);
}

#undef HIL_COPY
#undef HIL_COPY_STRING

}  // namespace hil::monitor
