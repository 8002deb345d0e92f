// hil-monitor as a real process: configuration errors, option errors, exit codes, signals.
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
const std::string kConfig = HIL_DDS_LOOPBACK_CONFIG;

// Rig names are unique per test process: other tests may publish on the same host and domain.
std::string unique_rig(const char* tag) {
  return fmt::format("{}-{}", tag, ::getpid());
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

TEST(MonitorProcess, BadOptionValueNamesOptionAndRange) {
  const std::string dir = hil::test::make_temp_dir();
  Process monitor({kMonitor, "--idle-timeout", "-1"}, dir + "/monitor.log");
  EXPECT_NE(monitor.wait(seconds(10)), 0);
  const std::string log = read_file(dir + "/monitor.log");
  EXPECT_NE(log.find("--idle-timeout: '-1' is not a number of seconds in [0.001, 86400]"),
            std::string::npos)
      << log;
  std::filesystem::remove_all(dir);
}

// A rig that fails at start-up never sends: --exit-on-end-of-run used to wait forever (and a
// script waiting for the monitor with it). --start-timeout ends it with 5 (issue 15).
TEST(MonitorProcess, ExitOnEndOfRunGivesUpOnARigThatNeverStarts) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string report = dir + "/report.json";
  Process monitor({kMonitor, "--dds-config", kConfig, "--rig", unique_rig("never"),
                   "--exit-on-end-of-run", "--start-timeout", "1.5", "--report-json", report},
                  dir + "/monitor.log");
  EXPECT_EQ(monitor.wait(seconds(15)), 5) << read_file(dir + "/monitor.log");
  const nlohmann::json j = nlohmann::json::parse(read_file(report));
  EXPECT_EQ(j.at("ended_by"), "start_timeout");
  EXPECT_GE(j.at("elapsed_s").get<double>(), 1.5);
  std::filesystem::remove_all(dir);
}

// Exit 5: the peer (the rig) never sent anything (README, exit codes).
TEST(MonitorProcess, NoSamplesWithExitOnEndOfRunExitsPeerMissing) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string report = dir + "/report.json";
  Process monitor({kMonitor, "--dds-config", kConfig, "--rig", unique_rig("silent"),
                   "--exit-on-end-of-run", "--duration", "1", "--report-json", report},
                  dir + "/monitor.log");
  EXPECT_EQ(monitor.wait(seconds(15)), 5);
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
