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
// - Keep-last 1 or 10 loses samples at 10 kHz: the cache overwrites them before the reader takes
//   them, and DDS reports nothing (sample_lost stays 0) - measured on the build VMs. Every sample
//   carries seq, so losses show up as gaps, never silently.
// - 10000, not 1000: the writer's keep-last history also bounds how long an unacknowledged sample
//   can wait for a retransmission. With 1000 (100 ms at 10 kHz) the 10 kHz test lost 187..5257 of
//   30000 samples in the ASan build on a loaded 2-core VM (load average 6); with 10000 (1 s) none.
//   The depth costs nothing while readers keep up (acknowledged samples leave the writer history,
//   taken ones the reader's); it caps memory at a few MB per endpoint when one lags.
inline constexpr int kTelemetryHistoryDepth = 10000;

// What a full writer history costs the rig's heap. Cyclone DDS 0.10 serializes every sample into a
// buffer it grows in 4 KiB steps (dds_ostream_grow), so each sample the writer still holds takes
// 4 KiB however small it is (~250 B here), plus the serdata and history node: 4324 B per held
// sample measured (tests/monitor/test_writer_history_memory.cpp): heaptrack showed 40.96 MiB
// of serialized samples and 1.44 MiB of nodes at the peak of a 120 s run. The writer history fills
// whenever a reader stops acknowledging for depth samples (a stalled monitor; discovery at start).
inline constexpr std::size_t kTelemetrySampleHeldBytes = 4096 + 512;
inline constexpr std::size_t kTelemetryWriterHistoryBytes =
    static_cast<std::size_t>(kTelemetryHistoryDepth) * kTelemetrySampleHeldBytes;

// Readers announce the rig they watch in their USER_DATA QoS: "hil.rig=<name>", or "hil.rig=*"
// for all rigs. TelemetryPublisher::wait_for_reader uses it to wait for a reader that wants its
// samples: with volatile QoS a reader receives everything written after the *writer* matched it
// (Cyclone to Cyclone), but samples written while the writer was matched only with some other
// reader are lost to it (measured: 3 of 15 runs lost the first 1..164 samples with an unrelated
// monitor on the same domain).
inline constexpr std::string_view kReaderRigUserDataPrefix = "hil.rig=";
inline constexpr std::string_view kAllRigs = "*";

}  // namespace hil::monitor
