// What a telemetry sample held in the writer history costs the rig's heap. hil-rig's default
// --heap-reserve-mib is derived from kTelemetryWriterHistoryBytes (depth x
// kTelemetrySampleHeldBytes): if the reserve is smaller than a full history, RSS grows whenever a
// monitor stalls, and the CI soak's RSS slope check fails (it did with 32 MiB). This measures the
// per-sample figure against a real hil-monitor that is stopped (SIGSTOP), so that nothing it was
// sent is acknowledged. Not in the ASan suite: its allocator is not glibc's, so mallinfo2 says
// nothing there.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "hil/monitor/telemetry_publisher.hpp"
#include "hil/monitor/telemetry_topic.hpp"
#include "hil/rt/heap_reserve.hpp"
#include "process.hpp"

namespace {

using namespace std::chrono_literals;

TEST(WriterHistoryMemory, AHeldSampleCostsWhatTheRigsHeapReserveAssumes) {
  const std::string rig = fmt::format("whc-{}", ::getpid());
  const std::string dir = hil::test::make_temp_dir();
  hil::monitor::TelemetryPublisher::use_dds_config(HIL_DDS_LOOPBACK_CONFIG);
  hil::monitor::TelemetryPublisher publisher(rig);
  hil::test::Process monitor({HIL_MONITOR_EXE, "--dds-config", HIL_DDS_LOOPBACK_CONFIG, "--rig",
                              rig, "--duration", "60", "--quiet"},
                             dir + "/monitor.log");
  ASSERT_TRUE(publisher.wait_for_reader(20s)) << hil::test::read_file(dir + "/monitor.log");
  hil::monitor::TelemetrySample s{};
  s.state_count = 4;
  s.sensor_count = 2;
  s.actuator_count = 1;
  // Warm Cyclone's pools with acknowledged samples first: only the held ones are measured.
  for (int i = 0; i < 200; ++i) {
    s.seq = static_cast<uint64_t>(i);
    ASSERT_TRUE(publisher.publish(s));
  }
  ASSERT_TRUE(publisher.wait_for_acks(10s));
  monitor.signal(SIGSTOP);
  std::this_thread::sleep_for(200ms);
  constexpr int kHeld = 3000;  // well below the history depth: every one of them stays
  const uint64_t before = hil::rt::heap_figures().in_use_bytes;
  for (int i = 0; i < kHeld; ++i) {
    s.seq = static_cast<uint64_t>(200 + i);
    ASSERT_TRUE(publisher.publish(s)) << "sample " << i << ": " << publisher.last_error();
  }
  const uint64_t after = hil::rt::heap_figures().in_use_bytes;
  monitor.signal(SIGCONT);
  const double per_sample = static_cast<double>(after - before) / kHeld;
  RecordProperty("held_sample_bytes", static_cast<int>(per_sample));
  // Held at all (the stopped monitor acknowledged nothing), and not above the assumed figure.
  EXPECT_GT(per_sample, 1024.0);
  EXPECT_LE(per_sample, static_cast<double>(hil::monitor::kTelemetrySampleHeldBytes));
  // The default reserve of hil-rig holds a full history (rig_options.hpp derives it from this).
  EXPECT_GE(static_cast<double>(hil::monitor::kTelemetryHistoryDepth) * per_sample,
            0.9 * static_cast<double>(hil::monitor::kTelemetryWriterHistoryBytes));
}

}  // namespace
