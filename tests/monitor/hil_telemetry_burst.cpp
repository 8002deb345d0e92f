// hil-telemetry-burst: test tool that publishes N synthetic telemetry samples at a fixed rate with
// TelemetryPublisher, end_of_run on the last. Waits for a matching reader before the first sample
// and for acknowledgements after the last, so a monitor started first sees every sample.
//
// Exit codes: 0 all published; 1 publish errors or unacknowledged tail; 2 DDS/config error;
// 3 no reader matched within --match-timeout.

#include <time.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

// GCC 12 reports a false -Wnull-dereference in std::string code that CLI11 inlines into main
// (CLI::detail::split); the warning is emitted at optimisation time, so a push/pop around the
// include does not reach it.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "hil/monitor/telemetry_publisher.hpp"
#include "hil/rt/clock.hpp"

namespace {

hil::monitor::TelemetrySample synthetic_sample(uint64_t seq, double rate_hz, int64_t now_ns) {
  hil::monitor::TelemetrySample s;
  s.seq = seq;
  s.rig_time_ns = now_ns;
  s.sim_time_s = static_cast<double>(seq) / rate_hz;
  s.state_count = 2;
  s.state[0] = 0.2 * std::sin(s.sim_time_s);  // rad
  s.state[1] = 0.2 * std::cos(s.sim_time_s);
  s.sensor_count = 1;
  s.sensor_counts[0] = static_cast<int32_t>(seq % 4096);
  s.actuator_count = 1;
  s.duty[0] = 0.5;
  s.cycles_total = seq + 1;
  s.frames_sent = seq + 1;
  s.frames_received = seq;
  s.dut_latency_last_ns = 30'000;
  s.dut_alive = true;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dds_config;
  std::string rig = "burst";
  uint64_t count = 1000;
  double rate_hz = 1000;
  double match_timeout_s = 10;
  int domain_id = 0;
  bool any_reader = false;
  CLI::App app{"hil-telemetry-burst: publish N synthetic telemetry samples at a fixed rate"};
  app.add_option("--dds-config", dds_config, "Cyclone DDS XML config (sets CYCLONEDDS_URI)");
  app.add_option("--domain", domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--rig", rig, "rig name (topic key, 1..31 characters)");
  app.add_option("--count", count, "number of samples")->check(CLI::Range(1, 100'000'000));
  app.add_option("--rate-hz", rate_hz, "samples per second")->check(CLI::Range(1.0, 100'000.0));
  app.add_option("--match-timeout", match_timeout_s, "seconds to wait for a reader")
      ->check(CLI::PositiveNumber);
  app.add_flag(
      "--any-reader", any_reader,
      "start once a reader of this rig or of all rigs matched (default: a reader of "
      "exactly this rig, e.g. hil-monitor --rig NAME, so unrelated monitors do not count)");
  CLI11_PARSE(app, argc, argv);

  try {
    if (!dds_config.empty()) hil::monitor::TelemetryPublisher::use_dds_config(dds_config);
    hil::monitor::TelemetryPublisher publisher(rig, domain_id);
    const auto match_timeout =
        std::chrono::milliseconds(static_cast<int64_t>(match_timeout_s * 1e3));
    const auto interest = any_reader ? hil::monitor::ReaderInterest::kThisRigOrAllRigs
                                     : hil::monitor::ReaderInterest::kThisRigOnly;
    if (!publisher.wait_for_reader(match_timeout, interest)) {
      fmt::print(stderr, "hil-telemetry-burst: no reader matched within {} s\n", match_timeout_s);
      return 3;
    }
    const auto period_ns = static_cast<int64_t>(1e9 / rate_hz);
    const int64_t start_ns = hil::rt::monotonic_ns() + period_ns;
    for (uint64_t i = 0; i < count; ++i) {
      // Absolute deadlines: a late wake-up does not shift the following samples.
      hil::rt::sleep_until_ns(start_ns + static_cast<int64_t>(i) * period_ns);
      hil::monitor::TelemetrySample s = synthetic_sample(i, rate_hz, hil::rt::monotonic_ns());
      s.end_of_run = i + 1 == count;
      publisher.publish(s);
    }
    const double elapsed_s = static_cast<double>(hil::rt::monotonic_ns() - start_ns) / 1e9;
    const bool acked = publisher.wait_for_acks(std::chrono::seconds(5));
    fmt::print("hil-telemetry-burst: rig '{}' published {} errors {} ({}) in {:.3f} s, acked {}\n",
               rig, publisher.published(), publisher.errors(), publisher.last_error(), elapsed_s,
               acked ? "yes" : "no");
    return (publisher.errors() == 0 && acked) ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "hil-telemetry-burst: {}\n", e.what());
    return 2;
  }
}
