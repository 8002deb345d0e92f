// hil-monitor end to end with real processes (hil-rig, hil-fw on a pty, hil-monitor over DDS):
// no telemetry gaps over 30 s at 1 kHz and 10 kHz, deadline checks that catch a late and a
// period-skipping firmware and pass a clean one, a monitor killed with SIGKILL and restarted, a
// monitor started before and one after the rig, and two rigs in two network namespaces seen by
// one monitor, a SIGKILLed rig reported lost within its liveliness lease, and two rigs with one
// name warned about on both sides and refused by the monitor's --check. Every rig name carries the
// test's pid: other rigs (a soak run, parallel tests) share DDS domain 0.
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "e2e_support.hpp"
#include "hil/rt/clock.hpp"
#include "process.hpp"
#include "rig_verdict.hpp"

namespace {

using hil::test::load_json;
using hil::test::Process;
using hil::test::read_file;
using hil::test::unique_rig_name;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kDdsConfig = HIL_SOURCE_DIR "/config/dds-loopback.xml";

using hil::rt::monotonic_ns;

// Checks for a shared, loaded 2-vCPU VM. The DUT checks use statistics that host noise hardly
// moves, with a wide margin between the reference firmware and the faults injected below:
// - the median response time (reference firmware: 0.2..0.6 ms even at load average 10; the p99
//   reached 3.9 ms there, so a p99 deadline would test the host, not the DUT),
// - the mean control period (frames per interval; a skipped period in 4 makes it 6.7 ms),
// - the period jitter limit only as a guard against gross errors (a period of more than 14 ms or
//   under 0 ms at p99/p1); single periods of the reference firmware reached 9.7 ms here,
// - the loop overrun budget wide open (multi-ms wake-up outliers say nothing about the DUT).
std::string write_checks(const std::string& dir) {
  const std::string path = dir + "/checks.toml";
  std::ofstream(path) << "[checks]\n"
                         "grace_s = 2.0\n"
                         "[loop]\n"
                         "max_overruns_per_s = 100000\n"
                         "[dut_response]\n"
                         "statistic = \"p50\"\n"
                         "deadline_ms = 2.5\n"
                         "[dut_period]\n"
                         "expected_ms = 5.0\n"
                         "tolerance_ms = 1.0\n"
                         "max_jitter_ms = 9.0\n"
                         "[frame_loss]\n"
                         "max_ratio = 0.01\n"
                         "min_frames = 100\n";
  return path;
}

std::vector<json> events_of(const json& monitor_report, const std::string& rig,
                            const std::string& kind) {
  std::vector<json> out;
  const json& r = monitor_report["rig_topics"]["rigs"][rig];
  for (const auto& e : r["events"]) {
    if (e["kind"] == kind) out.push_back(e);
  }
  return out;
}

struct RunResult {
  json rig, monitor;
  int monitor_rc = -1;
};

// One rig with the reference firmware (fw_args appended to its command line) and one monitor
// (extra_monitor_args appended) that exits at the rig's end of run.
RunResult run_rig_and_monitor(const std::string& dir, const std::string& rig, double duration_s,
                              int telemetry_rate_hz, const std::string& fw_args,
                              const std::vector<std::string>& extra_monitor_args,
                              const std::vector<std::string>& extra_rig_args = {}) {
  std::vector<std::string> margv{HIL_MONITOR, "--dds-config",         kDdsConfig,           "--rig",
                                 rig,         "--exit-on-end-of-run", "--idle-timeout",     "10",
                                 "--quiet",   "--report-json",        dir + "/monitor.json"};
  margv.insert(margv.end(), extra_monitor_args.begin(), extra_monitor_args.end());
  Process monitor(margv, dir + "/monitor.log");
  std::vector<std::string> rargv{HIL_RIG,
                                 "--rig-name",
                                 rig,
                                 "--link",
                                 "pty",
                                 "--dut-cmd",
                                 std::string(HIL_FW) + " --link {tty} " + fw_args,
                                 "--duration",
                                 std::to_string(duration_s),
                                 "--telemetry-rate-hz",
                                 std::to_string(telemetry_rate_hz),
                                 "--dds-config",
                                 kDdsConfig,
                                 "--wait-for-monitor",
                                 "20",
                                 "--quiet",
                                 "--report-json",
                                 dir + "/rig.json"};
  rargv.insert(rargv.end(), extra_rig_args.begin(), extra_rig_args.end());
  Process r(rargv, dir + "/rig.log");
  const auto limit = std::chrono::seconds(static_cast<int64_t>(duration_s * 3 + 60));
  const int rig_rc = r.wait(limit);
  RunResult out;
  out.monitor_rc = monitor.wait(40s);
  out.rig = load_json(dir + "/rig.json");
  EXPECT_TRUE(hil::test::verdict_not_about_the_plant(rig_rc, out.rig))
      << read_file(dir + "/rig.log");
  out.monitor = load_json(dir + "/monitor.json");
  return out;
}

void expect_no_gaps(const json& m, const json& rig_report, const std::string& rig) {
  ASSERT_TRUE(m["rigs"].contains(rig)) << m.dump(2);
  const json& t = m["rigs"][rig];
  EXPECT_EQ(t["gap_events"].get<uint64_t>(), 0u);
  EXPECT_EQ(t["missing_samples"].get<uint64_t>(), 0u);
  EXPECT_EQ(t["duplicates"].get<uint64_t>(), 0u);
  EXPECT_EQ(t["first_seq"].get<uint64_t>(), 0u);
  EXPECT_TRUE(t["end_of_run"].get<bool>());
  // Every sample the loop produced arrived, plus the end-of-run sample.
  EXPECT_EQ(t["samples_received"].get<uint64_t>(),
            rig_report["telemetry"]["pushed"].get<uint64_t>() + 1);
  EXPECT_EQ(rig_report["telemetry"]["queue_drops"].get<uint64_t>(), 0u);
  EXPECT_EQ(rig_report["telemetry"]["publish_errors"].get<uint64_t>(), 0u);
  // The 1 Hz topics have no gaps either.
  const json& rt = m["rig_topics"]["rigs"][rig];
  EXPECT_EQ(rt["timing_samples"]["missing"].get<uint64_t>(), 0u);
  EXPECT_EQ(rt["link_samples"]["missing"].get<uint64_t>(), 0u);
  EXPECT_EQ(rt["event_missing"].get<uint64_t>(), 0u);
}

// Figures for the log, never asserted (shared VM).
void print_figures(const char* tag, const json& m, const std::string& rig) {
  const json& l = m["rigs"][rig]["latency_ns"];
  std::array<char, 256> buf{};
  std::snprintf(buf.data(), buf.size(),
                "%llu samples, rig->monitor latency p50 %.1f us p99 %.1f us max %.1f us, "
                "monitor CPU %.1f %% of one CPU",
                static_cast<unsigned long long>(m["rigs"][rig]["samples_received"].get<uint64_t>()),
                l["p50"].get<double>() / 1e3, l["p99"].get<double>() / 1e3,
                l["max"].get<double>() / 1e3, m["cpu"]["percent_of_one_cpu"].get<double>());
  ::testing::Test::RecordProperty(tag, buf.data());
  std::printf("%s: %s\n", tag, buf.data());
}

// 30 s of plant time at 1 kHz telemetry with the clean firmware: no gap on any topic, every
// sample in the CSV recording, and --check passes (exit 0) after judging every interval.
TEST(MonitorE2E, Telemetry1kHzFor30sNoGapsRecordedAndCleanFirmwarePassesCheck) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string rig = unique_rig_name("m1k");
  const std::string csv = dir + "/t.csv";
  const RunResult r = run_rig_and_monitor(
      dir, rig, 30, 1000, "", {"--checks", write_checks(dir), "--check", "--record", csv});
  SCOPED_TRACE(read_file(dir + "/monitor.log"));
  expect_no_gaps(r.monitor, r.rig, rig);
  EXPECT_GT(r.monitor["rigs"][rig]["samples_received"].get<uint64_t>(), 29'900u);
  // Checks: ~28 judged intervals (30 s minus the 2 s grace), all passed - unless the host was
  // measurably too overloaded to run the firmware at 200 Hz, which no DUT check can tell from a
  // late DUT (measured at load average 21 on 2 vCPUs: the reference firmware's period reached
  // 390 ms). Then the verdict is reported as not judged, and the gap checks above still apply.
  EXPECT_GE(r.monitor["checks"]["intervals_checked"].get<uint64_t>(), 40u);  // timing + link
  EXPECT_GE(r.monitor["checks"]["rigs"][rig]["dut_response"]["evaluated"].get<uint64_t>(), 20u);
  const double overrun_ratio =
      static_cast<double>(r.rig["loop"]["overruns"].get<uint64_t>()) /
      static_cast<double>(std::max<uint64_t>(1, r.rig["loop"]["cycles"].get<uint64_t>()));
  const auto silent = std::count_if(r.rig["events"].begin(), r.rig["events"].end(),
                                    [](const json& e) { return e["kind"] == "dut_silent"; });
  if (overrun_ratio > 0.01 || silent > 0) {
    const std::string note = "clean-firmware verdict NOT JUDGED: host overloaded (loop overruns " +
                             std::to_string(overrun_ratio * 100) + " % of cycles, " +
                             std::to_string(silent) + " dut_silent events); monitor exit " +
                             std::to_string(r.monitor_rc);
    ::testing::Test::RecordProperty("check_verdict", note);
    std::printf("%s\n", note.c_str());
  } else {
    EXPECT_EQ(r.monitor_rc, 0) << r.monitor["checks"].dump(2);
    EXPECT_FALSE(r.monitor["checks"]["failed"].get<bool>());
    EXPECT_TRUE(events_of(r.monitor, rig, "deadline_miss").empty());
  }
  // Recording: one row per sample, no gap, one file (far below the default size limit).
  const json& rec = r.monitor["recording"];
  EXPECT_EQ(rec["rows"], r.monitor["rigs"][rig]["samples_received"]);
  EXPECT_EQ(rec["gap_events"].get<uint64_t>(), 0u);
  ASSERT_EQ(rec["files"].size(), 1u);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("rig,seq,gap_before,rig_time_ns,", 0), 0u) << header;
  uint64_t lines = 0;
  for (std::string line; std::getline(in, line);) lines += line.rfind('#', 0) == 0 ? 0 : 1;
  EXPECT_EQ(lines, rec["rows"].get<uint64_t>());  // "# ports" comment lines are not rows
  // Status and events of the rig arrived over their topics.
  const json& rt = r.monitor["rig_topics"]["rigs"][rig];
  EXPECT_EQ(rt["status"], "stopped");
  // The port table (hil_ports) arrived and was valid: the rig's plant and its ports.
  EXPECT_EQ(rt["ports"]["plant"], "rwp") << rt.dump(2);
  EXPECT_FALSE(rt["ports"]["sensors"].empty());
  EXPECT_EQ(r.monitor["rig_topics"]["rejected_port_tables"], 0);
  EXPECT_EQ(rt["config"]["telemetry_rate_hz"].get<double>(), 1000.0);
  EXPECT_EQ(events_of(r.monitor, rig, "rig_start").size(), 1u);
  EXPECT_EQ(events_of(r.monitor, rig, "rig_stop").size(), 1u);
  EXPECT_EQ(events_of(r.monitor, rig, "plant_started").size(), 1u);
  print_figures("telemetry_1khz", r.monitor, rig);
  std::filesystem::remove_all(dir);
}

// 30 s at 10 kHz telemetry (every plant step), recorded with rotation: no gaps. The publisher
// thread runs at SCHED_FIFO 10 (--publisher-priority, below the loop's 80): at SCHED_OTHER it
// drained only about half of the 10 000 samples/s on this VM when other real-time rigs shared it
// (docs/monitor.md, "Known limits").
TEST(MonitorE2E, Telemetry10kHzFor30sNoGapsRecordedWithRotation) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string rig = unique_rig_name("m10k");
  const RunResult r = run_rig_and_monitor(
      dir, rig, 30, 10000, "",
      {"--record", dir + "/t.csv", "--record-max-bytes", std::to_string(16 << 20)},
      {"--publisher-priority", "10"});
  SCOPED_TRACE(read_file(dir + "/monitor.log"));
  EXPECT_EQ(r.monitor_rc, 0);
  expect_no_gaps(r.monitor, r.rig, rig);
  EXPECT_GT(r.monitor["rigs"][rig]["samples_received"].get<uint64_t>(), 299'000u);
  const json& rec = r.monitor["recording"];
  EXPECT_EQ(rec["rows"], r.monitor["rigs"][rig]["samples_received"]);
  EXPECT_EQ(rec["gap_events"].get<uint64_t>(), 0u);
  EXPECT_GE(rec["files"].size(), 2u);  // ~60 MB in 16 MB files
  print_figures("telemetry_10khz", r.monitor, rig);
  std::filesystem::remove_all(dir);
}

// A firmware that answers 4.5 ms late: --check fails (exit 3) on dut_response (median > 2.5 ms),
// and the monitor published the violation as a deadline_miss event (received back over the events
// topic).
TEST(MonitorE2E, LateFirmwareFailsCheckWithDeadlineMissOnDutResponse) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string rig = unique_rig_name("mlate");
  const RunResult r = run_rig_and_monitor(dir, rig, 7, 1000, "--inject-delay-us 4500",
                                          {"--checks", write_checks(dir), "--check"});
  SCOPED_TRACE(read_file(dir + "/monitor.log"));
  EXPECT_EQ(r.monitor_rc, 1) << r.monitor["checks"].dump(2);
  const json& c = r.monitor["checks"]["rigs"][rig];
  EXPECT_GT(c["dut_response"]["violations"].get<uint64_t>(), 0u) << c.dump(2);
  EXPECT_GT(c["dut_response"]["worst"].get<double>(), 4.4);  // the median answer is >= 4.5 ms
  bool published = false;
  for (const auto& e : events_of(r.monitor, rig, "deadline_miss")) {
    published = published || (e["check"] == "dut_response" &&
                              e["source"].get<std::string>().rfind("monitor:", 0) == 0);
  }
  EXPECT_TRUE(published) << r.monitor["rig_topics"]["rigs"][rig]["events"].dump(2);
  EXPECT_NE(read_file(dir + "/monitor.log")
                .find("CHECK FAILED [" + rig +
                      "] deadline_miss "
                      "dut_response"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

// A firmware that skips every 4th control period: --check fails on dut_period (150 frames per
// second: a mean period of 6.7 ms against 5 +- 1 ms), published as a deadline_miss event.
TEST(MonitorE2E, SkippingFirmwareFailsCheckWithDeadlineMissOnDutPeriod) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string rig = unique_rig_name("mskip");
  const RunResult r = run_rig_and_monitor(dir, rig, 7, 1000, "--skip-every 4",
                                          {"--checks", write_checks(dir), "--check"});
  SCOPED_TRACE(read_file(dir + "/monitor.log"));
  EXPECT_EQ(r.monitor_rc, 1) << r.monitor["checks"].dump(2);
  const json& c = r.monitor["checks"]["rigs"][rig];
  EXPECT_GT(c["dut_period"]["violations"].get<uint64_t>(), 0u) << c.dump(2);
  EXPECT_GT(c["dut_period"]["worst"].get<double>(), 1.5);  // ~1.67 ms off
  bool published = false;
  for (const auto& e : events_of(r.monitor, rig, "deadline_miss")) {
    published = published || e["check"] == "dut_period";
  }
  EXPECT_TRUE(published) << r.monitor["rig_topics"]["rigs"][rig]["events"].dump(2);
  // Skipped periods are not lost frames: dut_seq does not advance when nothing is sent.
  EXPECT_EQ(r.monitor["rig_topics"]["rigs"][rig]["last_link"]["actuator_frames_lost"], 0u);
  std::filesystem::remove_all(dir);
}

// Overruns of the rig in [from_ns, to_ns) of its clock, from a monitor's CSV recording
// (overruns_total of the samples; same host, same CLOCK_MONOTONIC as the test).
uint64_t overruns_between(const std::string& csv, int64_t from_ns, int64_t to_ns) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) head.push_back(c);
  }
  std::size_t t_col = 0, o_col = 0;
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (head[i] == "rig_time_ns") t_col = i;
    if (head[i] == "overruns_total") o_col = i;
  }
  bool have_first = false;
  uint64_t first = 0, last = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cells.size() <= std::max(t_col, o_col)) continue;
    const int64_t t = std::stoll(cells[t_col]);
    if (t < from_ns || t >= to_ns) continue;
    const uint64_t o = std::stoull(cells[o_col]);
    if (!have_first) first = o;
    have_first = true;
    last = o;
  }
  return last - first;
}

// A monitor killed with SIGKILL mid-run (its DDS reader vanishes without a goodbye) and a new one
// started a second later do not disturb the rig: no link errors, no telemetry queue drops, no
// publish errors, and the monitors started before and after the rig both see it (status is
// transient-local). The overruns of the 3 s before and after the kill are printed, not asserted:
// this VM has multi-ms wake-up outliers (docs/timing.md), so a threshold would test the host.
TEST(MonitorE2E, SigkillMonitorMidRunAndRestartDoNotDisturbTheRigEarlyAndLateMonitorsSeeIt) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string rig = unique_rig_name("mkill");
  const auto monitor_argv = [&](const std::string& tag) {
    return std::vector<std::string>{HIL_MONITOR,
                                    "--dds-config",
                                    kDdsConfig,
                                    "--rig",
                                    rig,
                                    "--exit-on-end-of-run",
                                    "--idle-timeout",
                                    "10",
                                    "--quiet",
                                    "--record",
                                    dir + "/" + tag + ".csv",
                                    "--report-json",
                                    dir + "/" + tag + ".json"};
  };
  Process early(monitor_argv("early"), dir + "/early.log");
  Process victim(monitor_argv("victim"), dir + "/victim.log");
  std::this_thread::sleep_for(1s);  // both readers exist before the rig starts
  Process r({HIL_RIG, "--rig-name", rig, "--link", "pty", "--dut-cmd",
             std::string(HIL_FW) + " --link {tty}", "--duration", "14", "--dds-config", kDdsConfig,
             "--wait-for-monitor", "20", "--quiet", "--report-json", dir + "/rig.json"},
            dir + "/rig.log");
  // Wait for the run to be under way: the victim's recording reaches the disk (its 1 MB buffer
  // is full after ~5 s of telemetry), then kill it mid-run.
  for (int i = 0; i < 300; ++i) {
    std::error_code ec;
    if (std::filesystem::file_size(dir + "/victim.csv", ec) > 0 && !ec) break;
    std::this_thread::sleep_for(50ms);
  }
  std::this_thread::sleep_for(1s);
  const int64_t kill_ns = monotonic_ns();
  victim.signal(SIGKILL);
  EXPECT_EQ(victim.wait(10s), 128 + SIGKILL);
  std::this_thread::sleep_for(1s);
  Process late(monitor_argv("late"), dir + "/late.log");
  const int rig_rc = r.wait(90s);
  ASSERT_TRUE(hil::test::verdict_not_about_the_plant(rig_rc, load_json(dir + "/rig.json")))
      << read_file(dir + "/rig.log");
  ASSERT_EQ(early.wait(40s), 0) << read_file(dir + "/early.log");
  ASSERT_EQ(late.wait(40s), 0) << read_file(dir + "/late.log");

  const json rr = load_json(dir + "/rig.json");
  SCOPED_TRACE(rr.dump(2));
  // Link errors: none (decode errors, hang-ups). The monitor's path (queue, publisher) lost
  // nothing. TX drops and DUT-silent events come from a starved firmware process on a loaded host
  // (measured: 1173 TX drops at load average 9, with the monitors untouched): printed below.
  EXPECT_EQ(rr["link"]["frames_bad"].get<uint64_t>(), 0u);
  EXPECT_EQ(rr["link"]["hangups"].get<uint64_t>(), 0u);
  EXPECT_EQ(rr["telemetry"]["queue_drops"].get<uint64_t>(), 0u);
  EXPECT_EQ(rr["telemetry"]["publish_errors"].get<uint64_t>(), 0u);
  EXPECT_EQ(rr["telemetry"]["published"], rr["telemetry"]["pushed"].get<uint64_t>() + 1);
  const auto silent = std::count_if(rr["events"].begin(), rr["events"].end(),
                                    [](const json& e) { return e["kind"] == "dut_silent"; });

  // The monitor started before the rig saw all of it.
  const json em = load_json(dir + "/early.json");
  expect_no_gaps(em, rr, rig);
  // The one started after the rig (and after the kill) sees it: status and start event from the
  // transient-local history, telemetry from its first sample on without gaps.
  const json lm = load_json(dir + "/late.json");
  ASSERT_TRUE(lm["rigs"].contains(rig)) << lm.dump(2);
  const json& lt = lm["rigs"][rig];
  EXPECT_GT(lt["first_seq"].get<uint64_t>(), 0u);
  EXPECT_GT(lt["samples_received"].get<uint64_t>(), 3000u);
  EXPECT_EQ(lt["gap_events"].get<uint64_t>(), 0u);
  EXPECT_TRUE(lt["end_of_run"].get<bool>());
  EXPECT_EQ(lm["rig_topics"]["rigs"][rig]["status"], "stopped");
  EXPECT_EQ(lm["rig_topics"]["rigs"][rig]["config"]["duration_s"].get<double>(), 14.0);
  EXPECT_EQ(events_of(lm, rig, "rig_start").size(), 1u);  // written before this monitor existed

  const uint64_t before = overruns_between(dir + "/early.csv", kill_ns - 3'000'000'000, kill_ns);
  const uint64_t after = overruns_between(dir + "/early.csv", kill_ns, kill_ns + 3'000'000'000);
  const std::string note =
      "rig overruns in the 3 s before the SIGKILL: " + std::to_string(before) +
      ", in the 3 s after (kill + restart): " + std::to_string(after) +
      ", whole run: " + std::to_string(rr["loop"]["overruns"].get<uint64_t>()) +
      "; link TX drops " + std::to_string(rr["link"]["tx_dropped"].get<uint64_t>()) +
      ", dut_silent events " + std::to_string(silent);
  ::testing::Test::RecordProperty("overruns", note);
  std::printf("%s\n", note.c_str());
  std::filesystem::remove_all(dir);
}

// ---- A rig that vanishes, and two rigs with one name (issue 15) ----

// The checks of write_checks() without the DUT sections: these tests judge the rigs themselves.
std::string write_loop_checks(const std::string& dir) {
  const std::string path = dir + "/loop-checks.toml";
  std::ofstream(path) << "[checks]\ngrace_s = 1.0\n[loop]\nmax_overruns_per_s = 100000\n";
  return path;
}

std::vector<std::string> rig_argv(const std::string& dir, const std::string& rig,
                                  const std::string& tag, double duration_s) {
  return {HIL_RIG,
          "--rig-name",
          rig,
          "--link",
          "pty",
          "--dut-cmd",
          std::string(HIL_FW) + " --link {tty}",
          "--duration",
          std::to_string(duration_s),
          "--dds-config",
          kDdsConfig,
          "--wait-for-monitor",
          "20",
          "--quiet",
          "--report-json",
          dir + "/" + tag + ".json"};
}

std::vector<std::string> checking_monitor_argv(const std::string& dir, const std::string& rig) {
  // --idle-timeout far above the lease: the monitor must end through the lease, not through it.
  return {HIL_MONITOR,
          "--dds-config",
          kDdsConfig,
          "--rig",
          rig,
          "--exit-on-end-of-run",
          "--idle-timeout",
          "30",
          "--quiet",
          "--checks",
          write_loop_checks(dir),
          "--check",
          "--report-json",
          dir + "/monitor.json"};
}

bool failed_rig_check(const json& m, const std::string& rig, const std::string& check) {
  for (const auto& c : m["rig_checks"]) {
    if (c["rig"] == rig && c["check"] == check && !c["passed"].get<bool>()) return true;
  }
  return false;
}

// SIGKILL of the rig mid-run: its status writer's liveliness lease (2 s) runs out, the monitor
// reports the rig lost (event, report) and --check fails on rig_alive and end_of_run, within a
// few seconds and long before its idle timeout (30 s).
TEST(MonitorE2E, SigkilledRigIsReportedLostAndFailsCheckWithinTheLease) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string rig = unique_rig_name("mlost");
  Process monitor(checking_monitor_argv(dir, rig), dir + "/monitor.log");
  Process r(rig_argv(dir, rig, "rig", 30), dir + "/rig.log");
  // Under way: the monitor has judged a few intervals (1 s grace, 1 Hz statistics).
  std::this_thread::sleep_for(5s);
  ASSERT_TRUE(r.running()) << read_file(dir + "/rig.log");
  r.signal(SIGKILL);
  const int64_t kill_ns = monotonic_ns();
  EXPECT_EQ(r.wait(5s), 128 + SIGKILL);
  const int rc = monitor.wait(15s);
  const double detect_s = static_cast<double>(monotonic_ns() - kill_ns) / 1e9;
  const std::string log = read_file(dir + "/monitor.log");
  SCOPED_TRACE(log);
  EXPECT_EQ(rc, 1);
  EXPECT_LT(detect_s, 8.0);  // lease 2 s + polling; the idle timeout would be 30 s
  std::printf("rig lost reported %.2f s after the SIGKILL\n", detect_s);
  EXPECT_NE(log.find("RIG LOST [" + rig + "]"), std::string::npos);
  EXPECT_NE(log.find("rig_alive FAILED"), std::string::npos);
  const json m = load_json(dir + "/monitor.json");
  EXPECT_EQ(m["ended_by"], "rig_lost") << m.dump(2);
  const json& info = m["rig_topics"]["rigs"][rig];
  EXPECT_TRUE(info["lost"].get<bool>()) << info.dump(2);
  EXPECT_EQ(events_of(m, rig, "rig_lost").size(), 1u);
  EXPECT_TRUE(failed_rig_check(m, rig, "rig_alive")) << m["rig_checks"].dump(2);
  EXPECT_TRUE(failed_rig_check(m, rig, "end_of_run")) << m["rig_checks"].dump(2);
  std::filesystem::remove_all(dir);
}

// A scenario run seen by the monitor (issue 14): the rig's fault_start and fault_end events
// arrive on hil_events at the scenario's times, naming the fault, and --check judges the run
// with the fault in it. The library's link_delay scenario delays every frame 5 ms both ways from
// t=3 s to t=5 s: the DUT's answers then come 10 ms late, past the 2.5 ms p50 deadline.
TEST(MonitorE2E, AScenarioRunsFaultsReachTheMonitorAndItsCheckSeesTheDelay) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string rig = unique_rig_name("mscn");
  const RunResult r = run_rig_and_monitor(
      dir, rig, 8, 1000, "", {"--checks", write_checks(dir), "--check"},
      {"--scenario", HIL_SOURCE_DIR "/config/scenarios/rwp/fault_link_delay.toml"});
  SCOPED_TRACE(read_file(dir + "/monitor.log"));
  EXPECT_EQ(r.rig["scenario"]["name"], "fault_link_delay");
  const auto starts = events_of(r.monitor, rig, "fault_start");
  const auto ends = events_of(r.monitor, rig, "fault_end");
  ASSERT_EQ(starts.size(), 1u) << r.monitor["rig_topics"].dump(2);
  ASSERT_EQ(ends.size(), 1u);
  EXPECT_NEAR(starts[0]["sim_time_s"].get<double>(), 3.0, 0.01);
  EXPECT_NEAR(ends[0]["sim_time_s"].get<double>(), 5.0, 0.01);
  EXPECT_NE(starts[0]["text"].get<std::string>().find("link_delay (scenario event 0)"),
            std::string::npos)
      << starts[0].dump();
  // The rig measured the delay too: its DUT response p99 includes the 10 ms.
  EXPECT_GT(r.rig["dut_latency"]["p99_us"].get<double>(), 9000.0) << r.rig["dut_latency"].dump();
  // --check failed on the DUT's response in the fault's window only: the 2 s of delay span two
  // or three of the monitor's 1 s intervals, each p50 the 10 ms the delay adds (a miss carries
  // the rig's clock, not the plant's time).
  EXPECT_EQ(r.monitor_rc, 1) << r.monitor["checks"].dump(2);
  const auto misses = events_of(r.monitor, rig, "deadline_miss");
  EXPECT_GE(misses.size(), 1u) << r.monitor["checks"].dump(2);
  EXPECT_LE(misses.size(), 3u) << r.monitor["checks"].dump(2);
  for (const auto& m : misses) {
    EXPECT_EQ(m["check"], "dut_response") << m.dump();
    EXPECT_GT(m["value"].get<double>(), 10.0) << m.dump();
  }
  std::filesystem::remove_all(dir);
}

// Two rigs with one --rig-name on one domain: both warn naming the other's instance, the monitor
// warns and --check fails on unique_rig_name.
TEST(MonitorE2E, TwoRigsWithOneNameBothWarnAndTheMonitorRefusesTheRun) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string rig = unique_rig_name("mdup");
  Process monitor(checking_monitor_argv(dir, rig), dir + "/monitor.log");
  Process a(rig_argv(dir, rig, "rig-a", 5), dir + "/rig-a.log");
  Process b(rig_argv(dir, rig, "rig-b", 5), dir + "/rig-b.log");
  // Two 10 kHz rigs and their firmwares on 2 cores (ASan: 3 % late cycles): overload is not
  // what this test judges.
  for (auto [p, tag] : {std::pair{&a, "rig-a"}, std::pair{&b, "rig-b"}}) {
    const int rc = p->wait(40s);
    EXPECT_TRUE(hil::test::verdict_not_about_the_plant(rc, load_json(dir + "/" + tag + ".json")))
        << read_file(dir + "/" + tag + ".log");
  }
  const int rc = monitor.wait(20s);
  const std::string log = read_file(dir + "/monitor.log");
  SCOPED_TRACE(log);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(log.find("DUPLICATE RIG NAME [" + rig + "]"), std::string::npos);
  EXPECT_NE(log.find("unique_rig_name FAILED"), std::string::npos);
  for (const char* tag : {"rig-a", "rig-b"}) {
    EXPECT_NE(read_file(dir + "/" + tag + ".log").find("another rig named '" + rig + "'"),
              std::string::npos)
        << tag;
    EXPECT_EQ(load_json(dir + "/" + tag + ".json")["name_collisions"].get<uint64_t>(), 1u) << tag;
  }
  const json m = load_json(dir + "/monitor.json");
  const json& info = m["rig_topics"]["rigs"][rig];
  EXPECT_TRUE(info["duplicate_name"].get<bool>()) << info.dump(2);
  EXPECT_EQ(info["instances"].size(), 2u);
  EXPECT_TRUE(failed_rig_check(m, rig, "unique_rig_name")) << m["rig_checks"].dump(2);
  std::filesystem::remove_all(dir);
}

// ---- Two rigs in two network namespaces, one monitor in a third, joined by a bridge ----

struct CommandResult {
  int rc = -1;
  std::string output;
};

CommandResult run_command(const std::string& cmd) {
  CommandResult r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.output += buf.data();
  const int status = ::pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Namespaces hilA-<pid>, hilB-<pid> (rigs) and hilM-<pid> (monitor, with bridge br0); veth pairs
// from A and B into M. Removed in the destructor, whatever happened.
class NetnsLab {
 public:
  NetnsLab() : tag_(std::to_string(::getpid())) {}
  ~NetnsLab() {
    for (const auto& ns : created_) run_command("ip netns del " + ns);
  }
  std::string ns(char which) const { return std::string("hil") + which + "-" + tag_; }

  // "" on success, else the failing command and its output.
  std::string build() {
    for (const char which : {'A', 'B', 'M'}) {
      run_command("ip netns del " + ns(which));  // a leftover of a crashed run
      if (auto e = step("ip netns add " + ns(which)); !e.empty()) return e;
      created_.push_back(ns(which));
      if (auto e = step(in(which) + "ip link set lo up"); !e.empty()) return e;
    }
    if (auto e = step(in('M') + "ip link add br0 type bridge"); !e.empty()) return e;
    if (auto e = step(in('M') + "ip addr add 10.77.0.1/24 dev br0"); !e.empty()) return e;
    if (auto e = step(in('M') + "ip link set br0 up"); !e.empty()) return e;
    for (const char which : {'A', 'B'}) {
      const std::string peer = std::string("p") + which;
      if (auto e = step("ip link add eth0 netns " + ns(which) + " type veth peer name " + peer +
                        " netns " + ns('M'));
          !e.empty()) {
        return e;
      }
      if (auto e = step(in('M') + "ip link set " + peer + " master br0 up"); !e.empty()) return e;
      if (auto e = step(in(which) + "ip addr add " + address(which) + "/24 dev eth0"); !e.empty()) {
        return e;
      }
      if (auto e = step(in(which) + "ip link set eth0 up"); !e.empty()) return e;
    }
    // The bridge forwards once its ports are up; wait until A reaches B through it.
    // (No ping on the machine is not fatal: DDS discovery is what the test checks.)
    if (run_command("command -v ping").rc != 0) return "";
    for (int i = 0; i < 50; ++i) {
      if (run_command(in('A') + "ping -c 1 -W 1 " + address('B')).rc == 0) return "";
      std::this_thread::sleep_for(100ms);
    }
    return "";
  }

  static std::string address(char which) {
    return which == 'M' ? "10.77.0.1" : which == 'A' ? "10.77.0.2" : "10.77.0.3";
  }
  std::string in(char which) const { return "ip netns exec " + ns(which) + " "; }

  // Cyclone config for a participant in namespace which: its interface, unicast peers = the others.
  std::string write_dds_config(const std::string& dir, char which) const {
    const std::string path = dir + "/dds-" + which + ".xml";
    std::ofstream out(path);
    out << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><General>"
        << "<Interfaces><NetworkInterface name=\"" << (which == 'M' ? "br0" : "eth0")
        << "\"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
        << "<ParticipantIndex>auto</ParticipantIndex>"
        << "<MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><Peers>";
    for (const char other : {'A', 'B', 'M'}) {
      if (other != which) out << "<Peer Address=\"" << address(other) << "\"/>";
    }
    out << "</Peers></Discovery></Domain></CycloneDDS>\n";
    return path;
  }

 private:
  static std::string step(const std::string& cmd) {
    const CommandResult r = run_command(cmd);
    return r.rc == 0 ? std::string()
                     : "'" + cmd + "' failed (" + std::to_string(r.rc) + "): " + r.output;
  }

  std::string tag_;
  std::vector<std::string> created_;
};

// Discovery over a real network path: two rigs, each in its own network namespace with its own
// veth interface and unicast peers, and one monitor in a third namespace see each other through a
// bridge; the monitor (watching all rigs) receives both complete streams.
TEST(MonitorE2E, TwoRigsInTwoNetworkNamespacesAreBothSeenByOneMonitor) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root for ip netns (euid " << ::geteuid() << ")";
  CommandResult ip = run_command("command -v ip");
  if (ip.rc != 0) GTEST_SKIP() << "no 'ip' command (iproute2 not installed)";
  while (!ip.output.empty() && (ip.output.back() == '\n' || ip.output.back() == ' ')) {
    ip.output.pop_back();
  }
  const std::string ip_exe = ip.output;  // Process does not search PATH
  const CommandResult probe = run_command("ip netns add hilprobe-" + std::to_string(::getpid()));
  if (probe.rc != 0) {
    GTEST_SKIP() << "ip netns add is not possible here: " << probe.output;
  }
  run_command("ip netns del hilprobe-" + std::to_string(::getpid()));

  const std::string dir = hil::test::make_temp_dir();
  NetnsLab lab;
  const std::string error = lab.build();
  ASSERT_TRUE(error.empty()) << error;
  const std::string rig_a = unique_rig_name("netA"), rig_b = unique_rig_name("netB");
  Process monitor({ip_exe, "netns", "exec", lab.ns('M'), HIL_MONITOR, "--dds-config",
                   lab.write_dds_config(dir, 'M'), "--exit-on-end-of-run", "--idle-timeout", "10",
                   "--duration", "120", "--quiet", "--report-json", dir + "/monitor.json"},
                  dir + "/monitor.log");
  const auto rig_argv = [&](char which, const std::string& name) {
    return std::vector<std::string>{ip_exe,
                                    "netns",
                                    "exec",
                                    lab.ns(which),
                                    HIL_RIG,
                                    "--rig-name",
                                    name,
                                    "--link",
                                    "pty",
                                    "--dut-cmd",
                                    std::string(HIL_FW) + " --link {tty}",
                                    "--duration",
                                    "6",
                                    "--dds-config",
                                    lab.write_dds_config(dir, which),
                                    "--wait-for-monitor",
                                    "30",
                                    "--quiet",
                                    "--report-json",
                                    dir + "/rig-" + which + ".json"};
  };
  Process a(rig_argv('A', rig_a), dir + "/rig-A.log");
  Process b(rig_argv('B', rig_b), dir + "/rig-B.log");
  for (auto [p, which] : {std::pair{&a, "A"}, std::pair{&b, "B"}}) {
    const int rc = p->wait(90s);
    ASSERT_TRUE(
        hil::test::verdict_not_about_the_plant(rc, load_json(dir + "/rig-" + which + ".json")))
        << read_file(dir + "/rig-" + which + ".log");
  }
  ASSERT_EQ(monitor.wait(40s), 0) << read_file(dir + "/monitor.log");
  const json m = load_json(dir + "/monitor.json");
  SCOPED_TRACE(m.dump(2));
  const json ra = load_json(dir + "/rig-A.json"), rb = load_json(dir + "/rig-B.json");
  // Both rigs waited for a reader across the bridge before starting: each stream is complete.
  expect_no_gaps(m, ra, rig_a);
  expect_no_gaps(m, rb, rig_b);
  EXPECT_EQ(m["rig_topics"]["rigs"][rig_a]["status"], "stopped");
  EXPECT_EQ(m["rig_topics"]["rigs"][rig_b]["status"], "stopped");
  EXPECT_NE(m["rig_topics"]["rigs"][rig_a]["config"]["pid"],
            m["rig_topics"]["rigs"][rig_b]["config"]["pid"]);
  std::filesystem::remove_all(dir);
}

}  // namespace
