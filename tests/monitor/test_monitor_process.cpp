// hil-monitor and hil-telemetry-burst as real processes over config/dds-loopback.xml.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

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

TEST(MonitorProcess, Burst1kHzFor5sHasNoGaps) {
  run_burst(5000, 1000, "burst1k");
}

TEST(MonitorProcess, Burst10kHzFor3sHasNoGaps) {
  run_burst(30000, 10000, "burst10k");
}

TEST(MonitorProcess, MissingDdsConfigFailsNamingTheFile) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string missing = dir + "/no-such-dds.xml";
  Process monitor({kMonitor, "--dds-config", missing, "--duration", "1"}, dir + "/monitor.log");
  EXPECT_EQ(monitor.wait(seconds(10)), 2);
  const std::string log = read_file(dir + "/monitor.log");
  EXPECT_NE(log.find(missing), std::string::npos) << log;
  EXPECT_NE(log.find("does not exist"), std::string::npos) << log;
  std::filesystem::remove_all(dir);
}

TEST(MonitorProcess, InvalidDdsConfigIsASetupError) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string bad = dir + "/bad-dds.xml";
  std::ofstream(bad)
      << "<CycloneDDS><Domain><NoSuchSetting>1</NoSuchSetting></Domain></CycloneDDS>\n";
  Process monitor({kMonitor, "--dds-config", bad, "--duration", "1"}, dir + "/monitor.log");
  EXPECT_EQ(monitor.wait(seconds(10)), 2);
  const std::string log = read_file(dir + "/monitor.log");
  EXPECT_NE(log.find("DDS setup failed"), std::string::npos) << log;
  EXPECT_NE(log.find(bad), std::string::npos) << log;
  std::filesystem::remove_all(dir);
}

TEST(MonitorProcess, NoSamplesWithExitOnEndOfRunExitsTwo) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string report = dir + "/report.json";
  Process monitor({kMonitor, "--dds-config", kConfig, "--rig", unique_rig("silent"),
                   "--exit-on-end-of-run", "--duration", "1", "--report-json", report},
                  dir + "/monitor.log");
  EXPECT_EQ(monitor.wait(seconds(15)), 2);
  const std::string log = read_file(dir + "/monitor.log");
  EXPECT_NE(log.find("no telemetry received from rig"), std::string::npos) << log;
  const nlohmann::json j = nlohmann::json::parse(read_file(report));
  EXPECT_EQ(j.at("ended_by"), "duration");
  EXPECT_EQ(j.at("samples_received"), 0u);
  std::filesystem::remove_all(dir);
}

TEST(MonitorProcess, SigtermEndsWithReport) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string report = dir + "/report.json";
  Process monitor(
      {kMonitor, "--dds-config", kConfig, "--rig", unique_rig("sigterm"), "--report-json", report},
      dir + "/monitor.log");
  // The report file is created after the signal handlers are installed.
  const auto deadline = std::chrono::steady_clock::now() + seconds(10);
  while (!std::filesystem::exists(report) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(std::filesystem::exists(report));
  monitor.signal(SIGTERM);
  EXPECT_EQ(monitor.wait(seconds(10)), 0) << read_file(dir + "/monitor.log");
  const nlohmann::json j = nlohmann::json::parse(read_file(report));
  EXPECT_EQ(j.at("ended_by"), "signal");
  std::filesystem::remove_all(dir);
}

}  // namespace
