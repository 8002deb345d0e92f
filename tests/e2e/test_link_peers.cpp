// End to end with real processes (issue 15): who is on the far side of the pty (the rig itself,
// a restarted firmware, two firmwares) and a firmware that was stopped and continues.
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

std::size_t count_events(const json& report, const std::string& kind) {
  return report["event_counts"].value(kind, std::size_t{0});
}

// A rig on a pty published at `tty` (no DUT of its own); waits until the link exists.
void wait_for_path(const std::string& path, const std::string& log) {
  for (int i = 0; i < 500 && access(path.c_str(), F_OK) != 0; ++i) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(access(path.c_str(), F_OK), 0) << hil::test::read_file(log);
}

// The far side of the pty copies every byte back: the rig hears its own heartbeats (role 0) and
// sensor frames. It says so (link_looped_back, once) and the run fails.
TEST(LinkPeers, LoopedBackLinkIsReportedAndTheRunFails) {
  const std::string dir = hil::test::make_temp_dir();
  Process rig({HIL_RIG, "--rig-name", unique_rig_name("loopback"), "--link", "pty", "--dut-cmd",
               "exec cat <{tty} >{tty}", "--duration", "1", "--wait-for-dut", "0.2",
               "--no-telemetry", "--report-json", dir + "/rig.json"},
              dir + "/rig.log");
  ASSERT_EQ(rig.wait(30s), 1) << hil::test::read_file(dir + "/rig.log");
  const std::string log = hil::test::read_file(dir + "/rig.log");
  EXPECT_NE(log.find("link_looped_back"), std::string::npos) << log;
  const json r = load_json(dir + "/rig.json");
  SCOPED_TRACE(r.dump(2));
  EXPECT_EQ(count_events(r, "link_looped_back"), 1u);
  EXPECT_TRUE(r["dut_peer"]["looped_back"].get<bool>());
  EXPECT_GE(r["link"]["own_role_heartbeats"].get<uint64_t>(), 5u);  // 10 Hz over ~1 s
  EXPECT_GT(r["link"]["sensor_frames_received"].get<uint64_t>(), 500u);
  EXPECT_EQ(r["dut_latency"]["heartbeats_received"].get<uint64_t>(), 0u);  // none from a DUT
}

// Two firmware processes on one pty: their heartbeats carry two interleaved uptime sequences.
// The rig reports a second peer (once) and the run fails; it does not call it a restart.
TEST(LinkPeers, TwoFirmwaresOnOneLinkAreReportedAsASecondPeerAndTheRunFails) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string tty = dir + "/dut.tty";
  Process rig({HIL_RIG, "--rig-name", unique_rig_name("twofw"), "--link", "pty", "--pty-link", tty,
               "--duration", "3", "--wait-for-dut", "10", "--no-telemetry", "--report-json",
               dir + "/rig.json"},
              dir + "/rig.log");
  wait_for_path(tty, dir + "/rig.log");
  Process fw1({HIL_FW, "--device", tty, "--priority", "0"}, dir + "/fw1.log");
  std::this_thread::sleep_for(700ms);  // a distinct uptime: fw1 is ~0.7 s ahead of fw2
  Process fw2({HIL_FW, "--device", tty, "--priority", "0"}, dir + "/fw2.log");
  ASSERT_EQ(rig.wait(30s), 1) << hil::test::read_file(dir + "/rig.log");
  const json r = load_json(dir + "/rig.json");
  SCOPED_TRACE(r.dump(2));
  EXPECT_EQ(count_events(r, "dut_second_peer"), 1u);
  EXPECT_EQ(count_events(r, "dut_restarted"), 0u);
  EXPECT_TRUE(r["dut_peer"]["second_peer"].get<bool>());
  EXPECT_EQ(r["dut_peer"]["uptime_sequences"].get<uint64_t>(), 2u);
  EXPECT_FALSE(r["dut_peer"]["looped_back"].get<bool>());
}

// A firmware killed (SIGKILL) mid-run and started again: its uptime goes backwards and the old
// sequence never goes on. One dut_restarted event; a restart alone does not fail the run.
TEST(LinkPeers, KilledAndRestartedFirmwareIsReportedAsRestarted) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string tty = dir + "/dut.tty";
  Process rig({HIL_RIG, "--rig-name", unique_rig_name("restart"), "--link", "pty", "--pty-link",
               tty, "--duration", "3", "--wait-for-dut", "10", "--no-telemetry", "--report-json",
               dir + "/rig.json"},
              dir + "/rig.log");
  wait_for_path(tty, dir + "/rig.log");
  {
    Process fw1({HIL_FW, "--device", tty, "--priority", "0"}, dir + "/fw1.log");
    std::this_thread::sleep_for(1200ms);
    fw1.signal(SIGKILL);
    ASSERT_EQ(fw1.wait(5s), 128 + SIGKILL);
  }
  Process fw2({HIL_FW, "--device", tty, "--priority", "0"}, dir + "/fw2.log");
  // The pendulum is uncontrolled between the kill and fw2's first answer: it may miss the
  // default criterion (from 1.5 s); this test judges the restart.
  const int rc = rig.wait(30s);
  const json r = load_json(dir + "/rig.json");
  SCOPED_TRACE(r.dump(2));
  ASSERT_TRUE(hil::test::verdict_not_about_the_plant(rc, r))
      << hil::test::read_file(dir + "/rig.log");
  EXPECT_EQ(count_events(r, "dut_restarted"), 1u);
  EXPECT_EQ(count_events(r, "dut_second_peer"), 0u);
  EXPECT_EQ(r["dut_peer"]["restarts"].get<uint64_t>(), 1u);
  EXPECT_EQ(r["dut_peer"]["uptime_sequences"].get<uint64_t>(), 2u);
  for (const auto& e : r["events"]) {
    if (e["kind"] != "dut_restarted") continue;
    // At fw2's second heartbeat: after fw1's ~1 s of control, within fw2's start-up.
    EXPECT_GT(e["sim_time_s"].get<double>(), 0.5);
    EXPECT_LT(e["sim_time_s"].get<double>(), 3.0);
  }
}

// The firmware is stopped (SIGSTOP) for 0.5 s mid-run and continued. Meanwhile the rig's sensor
// frames pile up in the pty. The firmware must answer from the newest frame at once, not work
// through the backlog: at most 10 answers (50 ms at 200 Hz) to frames older than the rig's DUT
// timeout (50 ms), and no answer later than 50 ms. Before issue 15 the firmware's first period
// after the continue ran before it read its input, on the frame from before the stop: this test
// failed then with a DUT latency of 352 ms (and the estimator's difference across the stop
// kicked the pendulum over).
TEST(LinkPeers, StoppedFirmwareAnswersTheNewestSensorFrameSoonAfterItContinues) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string tty = dir + "/dut.tty";
  Process rig({HIL_RIG, "--rig-name", unique_rig_name("sigstop"), "--link", "pty", "--pty-link",
               tty, "--duration", "7", "--initial-angle-deg", "0.5", "--wait-for-dut", "10",
               // A halted MCU's PWM timer keeps its last duty; zeroing it would brake the wheel
               // and tip the pendulum over during the stop, whatever the firmware does after.
               "--on-dut-silent", "hold", "--no-telemetry", "--report-json", dir + "/rig.json"},
              dir + "/rig.log");
  wait_for_path(tty, dir + "/rig.log");
  Process fw({HIL_FW, "--device", tty, "--priority", "0"}, dir + "/fw.log");
  std::this_thread::sleep_for(3000ms);  // balanced by then: |theta| ~ 0.01 deg, the wheel slow
  fw.signal(SIGSTOP);
  std::this_thread::sleep_for(500ms);
  fw.signal(SIGCONT);
  // The pendulum may fall during the stop (see the end of the test); not judged here.
  const int rc = rig.wait(30s);
  const json r = load_json(dir + "/rig.json");
  SCOPED_TRACE(r.dump(2));
  ASSERT_TRUE(hil::test::verdict_not_about_the_plant(rc, r))
      << hil::test::read_file(dir + "/rig.log");
  EXPECT_EQ(count_events(r, "dut_silent"), 1u);  // the stop was seen
  EXPECT_EQ(count_events(r, "dut_back"), 1u);
  EXPECT_LE(r["dut_latency"]["stale_answers"].get<uint64_t>(), 10u);
  EXPECT_EQ(count_events(r, "dut_restarted"), 0u);  // a stopped DUT is not a restarted one
  EXPECT_EQ(count_events(r, "dut_second_peer"), 0u);
  // The answers after the continue are fresh: the largest latency is a few control periods, not
  // the ~400 ms of a firmware working through the backlog.
  EXPECT_LT(r["dut_latency"]["max_us"].get<double>(), 50'000.0);
  // Not asserted: that the pendulum stays up. 0.5 s without control tips it over in about half
  // of the runs even with fresh answers at once (measured with --on-dut-silent zero and hold:
  // it depends on the wheel and the held duty at the stop), so it would make the test flaky.
}

}  // namespace
