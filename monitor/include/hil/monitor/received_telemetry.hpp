#pragma once
// A telemetry sample as seen by the monitor: which rig sent it and when it was taken.

#include <array>
#include <cstdint>
#include <string_view>

#include "hil/monitor/telemetry_sample.hpp"
#include "hil/monitor/telemetry_topic.hpp"

namespace hil::monitor {

struct ReceivedTelemetry {
  std::array<char, kMaxRigNameLength + 1> rig_name{};  // NUL-terminated topic key
  TelemetrySample sample;
  int64_t receive_time_ns = 0;  // CLOCK_MONOTONIC when taken from the reader (same clock as rig)

  std::string_view rig() const { return std::string_view(rig_name.data()); }
};

}  // namespace hil::monitor
