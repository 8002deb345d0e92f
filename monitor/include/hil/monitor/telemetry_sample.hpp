#pragma once
// One telemetry sample as produced by the rig's real-time loop. Plain data (trivially copyable, no
// pointers) so it can pass through a lock-free queue from the RT thread to the publisher thread.

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace hil::monitor {

// kMaxSensors, kMaxActuators = link::kMaxChannels: telemetry carries every channel of a frame.
inline constexpr std::size_t kMaxStates = 8, kMaxSensors = 12, kMaxActuators = 12;

struct TelemetrySample {
  uint64_t seq = 0;         // +1 per sample; the monitor detects gaps with it
  int64_t rig_time_ns = 0;  // CLOCK_MONOTONIC at the sample
  double sim_time_s = 0;
  uint8_t state_count = 0, sensor_count = 0, actuator_count = 0;
  std::array<double, kMaxStates> state{};
  std::array<int32_t, kMaxSensors> sensor_counts{};
  std::array<double, kMaxActuators> duty{};
  // loop timing since the previous sample
  int64_t wakeup_latency_max_ns = 0, wakeup_latency_last_ns = 0, exec_time_max_ns = 0;
  uint64_t overruns_total = 0, cycles_total = 0;
  // link
  uint64_t frames_sent = 0, frames_received = 0, frames_bad = 0;
  int64_t dut_latency_last_ns = -1;  // -1: none yet
  bool dut_alive = false;
  bool end_of_run = false;  // last sample of a run
};
static_assert(std::is_trivially_copyable_v<TelemetrySample>);

}  // namespace hil::monitor
