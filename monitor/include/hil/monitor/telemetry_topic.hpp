#pragma once
// The DDS contract shared by TelemetryPublisher and TelemetrySubscriber (type:
// monitor/idl/telemetry.idl).

#include <cstddef>
#include <string_view>

namespace hil::monitor {

// DDS topic names may not contain '/', hence no "hil/telemetry".
inline constexpr const char* kTelemetryTopicName = "hil_telemetry";

// The key of the topic is the rig name, a bounded IDL string<31>.
inline constexpr std::size_t kMaxRigNameLength = 31;

// QoS on both sides: reliable, volatile, history keep-last kTelemetryHistoryDepth.
// Keep-last 1 or 10 loses samples at 10 kHz: the writer/reader cache overwrites them before the
// reader takes them, and DDS reports nothing (sample_lost stays 0) - measured on the build VMs.
// 1000 samples cover a 100 ms stall of the monitor at 10 kHz; losses beyond that show up in the
// sequence numbers, never silently.
inline constexpr int kTelemetryHistoryDepth = 1000;

// Readers announce the rig they watch in their USER_DATA QoS: "hil.rig=<name>", or "hil.rig=*"
// for all rigs. TelemetryPublisher::wait_for_reader uses it to wait for a reader that wants its
// samples: with volatile QoS a reader receives everything written after the *writer* matched it
// (Cyclone to Cyclone), but samples written while the writer was matched only with some other
// reader are lost to it (measured: 3 of 15 runs lost the first 1..164 samples with an unrelated
// monitor on the same domain).
inline constexpr std::string_view kReaderRigUserDataPrefix = "hil.rig=";
inline constexpr std::string_view kAllRigs = "*";

}  // namespace hil::monitor
