// hil-monitor and hil-telemetry-burst as real processes over config/dds-loopback.xml: every
// sample of a 1 kHz and a 10 kHz burst arrives. Registered RUN_SERIAL: a stream at 10 kHz with
// bounded DDS histories loses samples when the 2-core machine is overloaded for over a second.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace {

using hil::test::Process;
using hil::test::read_file;
using std::chrono::seconds;

const std::string kMonitor = HIL_MONITOR_EXE;
const std::string kBurst = HIL_TELEMETRY_BURST_EXE;
const std::string kConfig = HIL_DDS_LOOPBACK_CONFIG;

// Rig names are unique per test process: other tests may publish on the same host and domain.
std::string unique_rig(const char* tag) {
  return fmt::format("{}-{}", tag, ::getpid());
}

void run_burst(uint64_t count, double rate_hz, const char* tag) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string rig = unique_rig(tag);
  const std::string report = dir + "/report.json";
  const std::string monitor_log = dir + "/monitor.log", burst_log = dir + "/burst.log";
  Process monitor({kMonitor, "--dds-config", kConfig, "--rig", rig, "--exit-on-end-of-run",
                   "--idle-timeout", "5", "--duration", "120", "--quiet", "--report-json", report},
                  monitor_log);
  Process burst({kBurst, "--dds-config", kConfig, "--rig", rig, "--count", std::to_string(count),
                 "--rate-hz", fmt::format("{}", rate_hz), "--match-timeout", "20"},
                burst_log);
  const auto run_time = seconds(static_cast<int64_t>(static_cast<double>(count) / rate_hz) + 40);
  const int burst_rc = burst.wait(run_time);
  const int monitor_rc = monitor.wait(seconds(15));
  ASSERT_EQ(burst_rc, 0) << read_file(burst_log);
  ASSERT_EQ(monitor_rc, 0) << read_file(monitor_log);

  const nlohmann::json j = nlohmann::json::parse(read_file(report));
  ASSERT_TRUE(j.at("rigs").contains(rig)) << j.dump(2);
  const nlohmann::json& r = j.at("rigs").at(rig);
  EXPECT_EQ(j.at("ended_by"), "end_of_run") << j.dump(2);
  EXPECT_EQ(r.at("samples_received"), count) << j.dump(2);
  EXPECT_EQ(r.at("gap_events"), 0u) << j.dump(2);
  EXPECT_EQ(r.at("missing_samples"), 0u);
  EXPECT_EQ(r.at("duplicates"), 0u);
  EXPECT_EQ(r.at("out_of_order"), 0u);
  EXPECT_EQ(r.at("first_seq"), 0u);
  EXPECT_EQ(r.at("last_seq"), count - 1);
  EXPECT_EQ(r.at("end_of_run"), true);
  EXPECT_EQ(r.at("latency_ns").at("negative"), 0u);  // same host, same CLOCK_MONOTONIC

  // Figures for the log (no timing assertions: shared VM).
  const nlohmann::json& l = r.at("latency_ns");
  const std::string figures =
      fmt::format("rate {:.1f} Hz, latency rig->monitor p50 {} ns p99 {} ns max {} ns",
                  r.at("rate_hz").get<double>(), l.at("p50").get<int64_t>(),
                  l.at("p99").get<int64_t>(), l.at("max").get<int64_t>());
  ::testing::Test::RecordProperty("figures", figures);
  std::printf("%s: %s\n%s", tag, figures.c_str(), read_file(burst_log).c_str());
  std::filesystem::remove_all(dir);
}

TEST(MonitorBurst, Burst1kHzFor5sHasNoGaps) {
  run_burst(5000, 1000, "burst1k");
}

TEST(MonitorBurst, Burst10kHzFor3sHasNoGaps) {
  run_burst(30000, 10000, "burst10k");
}

}  // namespace
