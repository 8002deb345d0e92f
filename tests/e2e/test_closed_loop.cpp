// End to end with real processes: hil-rig, hil-fw on the far side of a pty, hil-monitor over DDS.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "e2e_support.hpp"
#include "process.hpp"
#include "rig_verdict.hpp"

namespace {

using hil::test::load_json;
using hil::test::Process;
using hil::test::unique_rig_name;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kDdsConfig = HIL_SOURCE_DIR "/config/dds-loopback.xml";

std::vector<json> events_of(const json& report, const std::string& kind) {
  std::vector<json> out;
  for (const auto& e : report["events"]) {
    if (e["kind"] == kind) out.push_back(e);
  }
  return out;
}

void expect_balanced_from_five_degrees(const json& r) {
  const auto& b = r["balance"];
  EXPECT_NEAR(r["rig"]["initial_angle_deg"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(b["plant_time_s"].get<double>(), 10.0, 1e-3);
  EXPECT_GT(b["max_abs_angle_deg"].get<double>(), 4.9);  // it really started at 5 degrees
  EXPECT_GE(b["last_time_above_threshold_s"].get<double>(), 0.0);
  EXPECT_LT(b["last_time_above_threshold_s"].get<double>(),
            2.0);  // below 0.5 deg within 2 s, for good
  EXPECT_LT(b["max_abs_angle_window_deg"].get<double>(), 0.5);
  EXPECT_GT(r["dut_latency"]["count"].get<uint64_t>(), 1900u);  // ~200 Hz answers over 10 s
  EXPECT_TRUE(events_of(r, "dut_silent").empty());
}

// From 5 degrees the LQR firmware brings |theta| below 0.5 degrees within 2 s and keeps it there
// to the end of a 10 s run; telemetry reaches the monitor at 1 kHz without a sequence gap.
TEST(ClosedLoop, FirmwareBalancesFromFiveDegreesWithTelemetryAtOneKilohertz) {
  const std::string rig_name_balance = unique_rig_name("balance");
  const std::string dir = hil::test::make_temp_dir();
  Process monitor(
      {HIL_MONITOR, "--dds-config", kDdsConfig, "--rig", rig_name_balance, "--exit-on-end-of-run",
       "--idle-timeout", "10", "--quiet", "--report-json", dir + "/monitor.json"},
      dir + "/monitor.log");
  Process rig(
      {HIL_RIG, "--rig-name", rig_name_balance, "--plant", "rwp", "--link", "pty", "--dut-cmd",
       std::string(HIL_FW) + " --link {tty}", "--duration", "10", "--initial-angle-deg", "5",
       "--dds-config", kDdsConfig, "--wait-for-monitor", "10", "--report-json", dir + "/rig.json"},
      dir + "/rig.log");
  const int rig_rc = rig.wait(60s);
  ASSERT_EQ(monitor.wait(30s), 0) << hil::test::read_file(dir + "/monitor.log");
  const json r = load_json(dir + "/rig.json");
  SCOPED_TRACE(r.dump(2));
  if (!hil::test::plant_not_judged(rig_rc, r)) {
    ASSERT_EQ(rig_rc, 0) << hil::test::read_file(dir + "/rig.log");
    expect_balanced_from_five_degrees(r);
  }
  EXPECT_EQ(r["link"]["frames_bad"].get<uint64_t>(), 0u);
  const json m = load_json(dir + "/monitor.json");
  SCOPED_TRACE(m.dump(2));
  const auto& rig_m = m["rigs"][rig_name_balance];
  EXPECT_EQ(rig_m["gap_events"].get<uint64_t>(), 0u);
  EXPECT_EQ(rig_m["missing_samples"].get<uint64_t>(), 0u);
  EXPECT_EQ(rig_m["first_seq"].get<uint64_t>(), 0u);
  // Every sample the rig produced arrived: the 1 kHz stream plus the end-of-run sample.
  EXPECT_EQ(rig_m["samples_received"].get<uint64_t>(),
            r["telemetry"]["pushed"].get<uint64_t>() + 1);
  EXPECT_GT(rig_m["samples_received"].get<uint64_t>(), 9'900u);
  EXPECT_EQ(r["telemetry"]["queue_drops"].get<uint64_t>(), 0u);
}

// The firmware stops after 1 s: the pendulum falls, the rig reports the DUT silent within 100 ms,
// nothing crashes; a new firmware process connects and frames flow again.
TEST(ClosedLoop, SilentFirmwareIsDetectedAndAReconnectingOneIsServed) {
  const std::string rig_name_silent = unique_rig_name("silent");
  const std::string dir = hil::test::make_temp_dir();
  const std::string tty = dir + "/dut.tty";
  Process rig(
      {HIL_RIG, "--rig-name", rig_name_silent, "--link", "pty", "--pty-link", tty, "--duration",
       "6", "--wait-for-dut", "10", "--no-telemetry", "--report-json", dir + "/rig.json"},
      dir + "/rig.log");
  for (int i = 0; i < 500 && access(tty.c_str(), F_OK) != 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(access(tty.c_str(), F_OK), 0) << hil::test::read_file(dir + "/rig.log");
  {
    Process fw1({HIL_FW, "--link", tty, "--exit-after", "1"}, dir + "/fw1.log");
    ASSERT_EQ(fw1.wait(10s), 0) << hil::test::read_file(dir + "/fw1.log");
  }
  // Long enough for a well-balanced pendulum (|theta| ~ 0.01 deg) to fall: e^(6.45/s * 1.2 s) ~
  // 2000.
  std::this_thread::sleep_for(2500ms);
  Process fw2({HIL_FW, "--link", tty}, dir + "/fw2.log");
  // The pendulum fell while the firmware was away: the run's verdict fails (exit 1).
  ASSERT_EQ(rig.wait(30s), 1) << hil::test::read_file(dir + "/rig.log");
  fw2.wait(5s);  // exits when the rig hangs up
  const json r = load_json(dir + "/rig.json");
  SCOPED_TRACE(r.dump(2));

  const auto silent = events_of(r, "dut_silent");
  const auto back = events_of(r, "dut_back");
  ASSERT_EQ(silent.size(), 1u);
  ASSERT_EQ(back.size(), 1u);
  // Reported within 100 ms of the last actuator frame (value: silence when reported).
  EXPECT_LT(silent[0]["value_ms"].get<double>(), 100.0);
  EXPECT_GT(silent[0]["value_ms"].get<double>(), 40.0);
  EXPECT_NEAR(silent[0]["sim_time_s"].get<double>(), 1.0, 0.3);
  EXPECT_GT(back[0]["sim_time_s"].get<double>(), silent[0]["sim_time_s"].get<double>() + 1.0);
  EXPECT_FALSE(events_of(r, "link_down").empty());
  EXPECT_FALSE(events_of(r, "link_up").empty());
  EXPECT_GE(r["link"]["hangups"].get<uint64_t>(), 1u);
  EXPECT_GE(r["link"]["reconnects"].get<uint64_t>(), 1u);
  // The pendulum fell while nobody controlled it (more than 20 degrees from upright).
  EXPECT_GT(r["balance"]["max_abs_angle_deg"].get<double>(), 20.0);
  // Frames flowed after the reconnect: ~200 Hz for the last ~2.5 s on top of the first second.
  EXPECT_GT(r["dut_latency"]["actuator_frames"].get<uint64_t>(), 200u + 300u);
  EXPECT_EQ(r["link"]["frames_bad"].get<uint64_t>(), 0u);
}

// SIGTERM mid-run: the rig stops at a cycle boundary, flushes its telemetry (the monitor sees the
// end-of-run sample and no gap), writes its final report and exits 130: a run cut short has not
// passed (docs: exit codes).
TEST(ClosedLoop, SigtermStopsCleanlyWithReportAndTelemetryFlushed) {
  const std::string rig_name_sigterm = unique_rig_name("sigterm");
  const std::string dir = hil::test::make_temp_dir();
  Process monitor(
      {HIL_MONITOR, "--dds-config", kDdsConfig, "--rig", rig_name_sigterm, "--exit-on-end-of-run",
       "--idle-timeout", "10", "--quiet", "--report-json", dir + "/monitor.json"},
      dir + "/monitor.log");
  Process rig({HIL_RIG, "--rig-name", rig_name_sigterm, "--link", "pty", "--dut-cmd",
               std::string(HIL_FW) + " --link {tty}", "--duration", "60", "--dds-config",
               kDdsConfig, "--wait-for-monitor", "10", "--report-json", dir + "/rig.json"},
              dir + "/rig.log");
  // Wait until the run is under way (the monitor's first samples), then 1.5 s more.
  std::this_thread::sleep_for(4s);
  rig.signal(SIGTERM);
  ASSERT_EQ(rig.wait(20s), 130) << hil::test::read_file(dir + "/rig.log");
  ASSERT_EQ(monitor.wait(20s), 0) << hil::test::read_file(dir + "/monitor.log");
  const json r = load_json(dir + "/rig.json");
  EXPECT_TRUE(r["interrupted"].get<bool>());
  EXPECT_LT(r["balance"]["plant_time_s"].get<double>(), 59.0);
  EXPECT_GT(r["balance"]["plant_time_s"].get<double>(), 0.5);
  const json m = load_json(dir + "/monitor.json");
  const auto& rig_m = m["rigs"][rig_name_sigterm];
  EXPECT_TRUE(rig_m["end_of_run"].get<bool>());
  EXPECT_EQ(rig_m["gap_events"].get<uint64_t>(), 0u);
  EXPECT_EQ(rig_m["samples_received"].get<uint64_t>(),
            r["telemetry"]["pushed"].get<uint64_t>() + 1);
}

// SIGINT while the rig waits for a monitor (--wait-for-monitor may be an hour): it stops at
// once, starts no DUT and exits 130 (issue 15: the wait used to ignore signals, then run anyway).
TEST(ClosedLoop, SigintDuringWaitForMonitorStopsBeforeTheDutStarts) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string marker = dir + "/dut-started";
  Process rig({HIL_RIG, "--rig-name", unique_rig_name("waitint"), "--link", "pty", "--dut-cmd",
               "touch " + marker, "--duration", "5", "--dds-config", kDdsConfig,
               "--wait-for-monitor", "600", "--report-json", dir + "/rig.json"},
              dir + "/rig.log");
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(rig.running()) << hil::test::read_file(dir + "/rig.log");
  rig.signal(SIGINT);
  ASSERT_EQ(rig.wait(5s), 130) << hil::test::read_file(dir + "/rig.log");
  EXPECT_NE(hil::test::read_file(dir + "/rig.log").find("interrupted during set-up"),
            std::string::npos);
  EXPECT_NE(access(marker.c_str(), F_OK), 0) << "the DUT was started after the interrupt";
}

// A publisher thread at or above the loop's priority could delay the loop: refused before
// anything starts, naming the option and the allowed range.
TEST(ClosedLoop, PublisherPriorityAtTheLoopsPriorityIsRefused) {
  const std::string dir = hil::test::make_temp_dir();
  Process r({HIL_RIG, "--rig-name", unique_rig_name("pubprio"), "--link", "pty", "--priority", "50",
             "--publisher-priority", "50", "--no-telemetry", "--duration", "1"},
            dir + "/rig.log");
  EXPECT_EQ(r.wait(20s), 2);
  const std::string log = hil::test::read_file(dir + "/rig.log");
  EXPECT_NE(log.find("--publisher-priority 50 must be below the loop's --priority 50 (allowed "
                     "0..49)"),
            std::string::npos)
      << log;
}

}  // namespace

namespace {

// A firmware built for another plant (hil-fw --plant cart_pendulum against an rwp rig): its
// heartbeat declares the cart, the rig refuses its actuator frames with a named event, and the
// run fails (exit 1) instead of "balancing" with a controller for the wrong machine.
TEST(ClosedLoop, DutForAnotherPlantIsRefusedWithANamedEventAndTheRunFails) {
  const std::string dir = hil::test::make_temp_dir();
  Process rig(
      {HIL_RIG, "--rig-name", unique_rig_name("wrongplant"), "--plant", "rwp", "--link", "pty",
       "--dut-cmd", std::string(HIL_FW) + " --plant cart_pendulum --link serial --device {tty}",
       "--duration", "1", "--wait-for-dut", "1", "--no-telemetry", "--report-json",
       dir + "/rig.json"},
      dir + "/rig.log");
  const std::string log_path = dir + "/rig.log";
  ASSERT_EQ(rig.wait(30s), 1) << hil::test::read_file(log_path);
  const std::string log = hil::test::read_file(log_path);
  EXPECT_NE(log.find("dut_wrong_plant"), std::string::npos) << log;
  EXPECT_NE(log.find("the DUT declares plant id 2"), std::string::npos) << log;
  const json r = load_json(dir + "/rig.json");
  EXPECT_TRUE(r["dut_plant"]["refused"].get<bool>());
  EXPECT_EQ(r["dut_plant"]["rig_plant_id"].get<int>(), 1);
  EXPECT_EQ(r["dut_plant"]["dut_plant_id"].get<int>(), 2);
  EXPECT_GT(r["dut_plant"]["refused_actuator_frames"].get<uint64_t>(), 0u);
  EXPECT_EQ(events_of(r, "dut_wrong_plant").size(), 1u);
}

// The same firmware for the right plant is accepted (the check does not refuse everything).
TEST(ClosedLoop, DutForThisPlantIsAcceptedAndDeclaresTheSamePortTable) {
  const std::string dir = hil::test::make_temp_dir();
  Process rig({HIL_RIG, "--rig-name", unique_rig_name("rightplant"), "--plant", "rwp", "--link",
               "pty", "--dut-cmd", std::string(HIL_FW) + " --plant rwp --device {tty}",
               // 3 s: settled from 5 deg by the default criterion's window (from 1.5 s)
               "--duration", "3", "--no-telemetry", "--report-json", dir + "/rig.json"},
              dir + "/rig.log");
  const int rc = rig.wait(30s);
  const json r = load_json(dir + "/rig.json");
  ASSERT_TRUE(hil::test::verdict_not_about_the_plant(rc, r))
      << hil::test::read_file(dir + "/rig.log");
  EXPECT_FALSE(r["dut_plant"]["refused"].get<bool>());
  EXPECT_EQ(r["dut_plant"]["dut_plant_id"].get<int>(), 1);
  EXPECT_EQ(r["dut_plant"]["dut_port_table_hash"], r["dut_plant"]["rig_port_table_hash"]);
  EXPECT_EQ(r["dut_plant"]["refused_actuator_frames"].get<uint64_t>(), 0u);
}

// A DUT that opens its port but reads nothing for 1.5 s (a slow start-up) while --wait-for-dut
// holds the plant: the rig sends a sensor frame only every 100 ms until it hears the DUT, so no
// backlog piles up in the pty (before: 1.5 s x 1 kHz of frames, tx_dropped and a jump of
// hundreds of frames in the DUT's first read), and the run is clean.
TEST(ClosedLoop, ALateReadingDutFindsNoBacklogOfStaleFrames) {
  const std::string dir = hil::test::make_temp_dir();
  Process rig(
      {HIL_RIG, "--rig-name", unique_rig_name("late"), "--link", "pty", "--dut-cmd",
       "exec 3<>{tty}; sleep 1.5; exec " + std::string(HIL_FW) + " --device {tty}", "--duration",
       "2", "--wait-for-dut", "10", "--no-telemetry", "--report-json", dir + "/rig.json"},
      dir + "/rig.log");
  const int rc = rig.wait(30s);
  const json r = load_json(dir + "/rig.json");
  SCOPED_TRACE(r.dump(2));
  ASSERT_TRUE(hil::test::verdict_not_about_the_plant(rc, r))
      << hil::test::read_file(dir + "/rig.log");
  EXPECT_EQ(r["link"]["tx_dropped"].get<uint64_t>(), 0u);
  // The DUT's first answer may name the one frame that waited for it (< 100 ms old); no more.
  EXPECT_LE(r["dut_latency"]["stale_answers"].get<uint64_t>(), 1u);
  EXPECT_TRUE(events_of(r, "dut_wait_timed_out").empty());
  // 2 s of plant at 1 kHz after the wait, plus ~15 frames while the DUT was unheard.
  const auto sent = r["dut_latency"]["sensor_frames_sent"].get<uint64_t>();
  EXPECT_LT(sent, 2000u + 100u);
  EXPECT_GT(sent, 1900u);
  EXPECT_EQ(r["link"]["frames_bad"].get<uint64_t>(), 0u);
}

}  // namespace
