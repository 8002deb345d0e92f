#pragma once
// The rig's DDS topics besides hil_telemetry (types: monitor/idl/rig_topics.idl): 1 Hz timing and
// link statistics, events, and the rig's status and configuration. The C++ side of each type is a
// trivially copyable struct (fixed-size strings), so the 1 Hz statistics can leave the RT loop
// through a lock-free queue like the telemetry samples. QoS per topic: docs/monitor.md.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "hil/monitor/telemetry_topic.hpp"

namespace hil::monitor {

inline constexpr const char* kTimingTopicName = "hil_timing";
inline constexpr const char* kLinkTopicName = "hil_link";
inline constexpr const char* kEventTopicName = "hil_events";
inline constexpr const char* kStatusTopicName = "hil_rig_status";

// Reliable, volatile, keep-last 100 (100 s at 1 Hz): a reader that stalls for a while still gets
// every statistics sample; seq shows any loss.
inline constexpr int kStatisticsHistoryDepth = 100;
// Reliable, transient-local, keep-last 100 per (rig, source): a monitor started late still sees
// the rig's start and the faults so far.
inline constexpr int kEventHistoryDepth = 100;
// Reliable, transient-local, keep-last 1: the rig's current state for monitors started after it.
inline constexpr int kStatusHistoryDepth = 1;
// A reader of hil_rig_status keeps more: two rigs with one name write the same instance, and a
// monitor must see both statuses even when they arrive together (duplicate detection).
inline constexpr int kStatusReaderHistoryDepth = 16;

// The liveliness lease of the rig's status writer (automatic liveliness: Cyclone's own threads
// assert it, the rig's loop and publisher threads do nothing for it). A rig that sends nothing for
// this long (SIGKILL, crash, power, network) is "lost" at every monitor: its writer is reported
// not alive, within about the lease plus the monitor's 50 ms polling. Short enough for a CI
// verdict in seconds, long enough that a loaded host does not lose a live rig (Cyclone's threads
// renew it several times per lease). docs/monitor.md "Lost rigs".
inline constexpr std::chrono::milliseconds kRigLivelinessLease{2000};

// A NUL-terminated string of at most N characters (an IDL string<N>).
template <std::size_t N>
using FixedString = std::array<char, N + 1>;

// M = N + 1 (deducible, unlike N through the alias).
template <std::size_t M>
void set_fixed(std::array<char, M>& to, std::string_view from) noexcept {
  const std::size_t n = std::min(from.size(), M - 1);
  std::copy_n(from.data(), n, to.data());
  std::fill(to.begin() + static_cast<std::ptrdiff_t>(n), to.end(), '\0');
}

template <std::size_t M>
std::string_view view(const std::array<char, M>& s) noexcept {
  return std::string_view(s.data(), std::find(s.begin(), s.end(), '\0') - s.begin());
}

using RigName = FixedString<kMaxRigNameLength>;

struct TimingStatisticsSample {
  RigName rig_name{};  // set by the writer
  uint64_t seq = 0;    // set by the writer
  int64_t rig_time_ns = 0, interval_ns = 0;
  uint64_t cycles_total = 0, overruns_total = 0, overruns_interval = 0, skipped_periods_total = 0;
  int64_t wakeup_p50_ns = 0, wakeup_p99_ns = 0, wakeup_max_ns = 0, wakeup_max_total_ns = 0;
  uint64_t telemetry_drained = 0, telemetry_queue_drops = 0, telemetry_published = 0,
           telemetry_publish_errors = 0, snapshot_queue_drops = 0;
};

struct LinkStatisticsSample {
  RigName rig_name{};
  uint64_t seq = 0;
  int64_t rig_time_ns = 0, interval_ns = 0;
  uint64_t frames_sent = 0, frames_received = 0, frames_bad = 0, tx_dropped = 0, hangups = 0;
  uint64_t sensor_frames_sent = 0, actuator_frames = 0, actuator_frames_lost = 0,
           unmatched_actuator_frames = 0;
  uint64_t sensor_frames_interval = 0, actuator_frames_interval = 0, actuator_lost_interval = 0,
           frames_bad_interval = 0;
  uint64_t dut_latency_count = 0;
  int64_t dut_latency_p50_ns = 0, dut_latency_p99_ns = 0, dut_latency_max_ns = 0;
  uint64_t dut_period_count = 0;
  int64_t dut_period_min_ns = 0, dut_period_p01_ns = 0, dut_period_p50_ns = 0,
          dut_period_p99_ns = 0, dut_period_max_ns = 0;
  bool dut_alive = false, link_up = false;
};

struct EventSample {
  RigName rig_name{};        // the rig the event is about; empty: the writer's rig
  FixedString<31> source{};  // set by the writer
  uint64_t seq = 0;          // set by the writer
  int64_t time_ns = 0;
  double sim_time_s = -1;
  FixedString<31> kind{};
  FixedString<31> check{};
  double value = 0, limit = 0;
  FixedString<159> text{};
};

struct RigStatusSample {
  RigName rig_name{};
  uint64_t seq = 0;
  uint64_t instance_id = 0;  // set by the writer (RigTopicsWriter::instance_id())
  int64_t rig_time_ns = 0;
  FixedString<15> state{};  // "starting", "running", "stopped"
  FixedString<63> host{};
  int32_t pid = 0;
  FixedString<31> plant{};
  FixedString<15> link{};
  FixedString<63> link_path{};
  FixedString<159> dut_command{};
  double loop_rate_hz = 0, sensor_rate_hz = 0, telemetry_rate_hz = 0, duration_s = 0;
  bool rt_fully_granted = false;
  // Not on the wire: the DDS publication handle of the writer, filled in by RigTopicsReader.
  uint64_t writer_handle = 0;
};

static_assert(std::is_trivially_copyable_v<TimingStatisticsSample>);
static_assert(std::is_trivially_copyable_v<LinkStatisticsSample>);
static_assert(std::is_trivially_copyable_v<EventSample>);
static_assert(std::is_trivially_copyable_v<RigStatusSample>);

}  // namespace hil::monitor
