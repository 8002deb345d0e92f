// hil-soak end to end: a 60 s soak with real rig, firmware and monitor processes; and the report
// from a recorded (unfinished) run directory.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "process.hpp"
#include "rig_verdict.hpp"

using namespace std::chrono_literals;
namespace fs = std::filesystem;

TEST(SoakEndToEnd, ShortRunPassesAndWritesTheReport) {
  const std::string dir = hil::test::make_temp_dir() + "/run";
  hil::test::Process soak({HIL_SOAK, "run", "--config", HIL_SOAK_SHORT_CONFIG, "--out", dir},
                          dir + ".log");
  const int rc = soak.wait(240s);
  const std::string log = hil::test::read_file(dir + ".log");
  ASSERT_TRUE(fs::exists(dir + "/soak-report.json")) << log;
  const auto report = nlohmann::json::parse(hil::test::read_file(dir + "/soak-report.json"));
  EXPECT_EQ(rc, 0) << log << report["checks"].dump(2);
  EXPECT_EQ(report["verdict"], "pass");
  EXPECT_TRUE(report["run"]["complete"].get<bool>());
  EXPECT_EQ(report["run"]["rig_exit"], 0);
  // Every process was sampled through the whole run, and the fits used the post-warm-up samples.
  ASSERT_EQ(report["processes"].size(), 3u);
  for (const auto& p : report["processes"]) {
    EXPECT_GE(p["samples_fitted"].get<int>(), 10) << p.dump();
    EXPECT_TRUE(p.contains("rss_slope_kib_per_h")) << p.dump();
  }
  EXPECT_GE(report["intervals"].size(), 3u);
  EXPECT_GT(report["timing"]["cycles"].get<double>(), 500000.0);
  EXPECT_GT(report["logs"]["bytes"].get<double>(), 0.0);
  const std::string md = hil::test::read_file(dir + "/soak-report.md");
  EXPECT_NE(md.find("**Verdict: PASS**"), std::string::npos);
  EXPECT_NE(md.find("KiB/h"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/trends.svg"));
  EXPECT_NE(hil::test::read_file(dir + "/trends.svg").find("<svg"), std::string::npos);
}

// The leak check can fail: a rig that leaks 16 KiB/s (hidden --debug-leak-kib-per-s) fails the
// RSS slope and growth checks on its real /proc samples, and the soak exits 1.
TEST(SoakEndToEnd, ALeakingRigFailsTheVerdict) {
  const std::string dir = hil::test::make_temp_dir() + "/run";
  hil::test::Process soak({HIL_SOAK, "run", "--config", HIL_SOAK_LEAK_CONFIG, "--out", dir},
                          dir + ".log");
  const int rc = soak.wait(200s);
  const std::string log = hil::test::read_file(dir + ".log");
  ASSERT_TRUE(fs::exists(dir + "/soak-report.json")) << log;
  const auto report = nlohmann::json::parse(hil::test::read_file(dir + "/soak-report.json"));
  EXPECT_EQ(rc, 1) << log;
  EXPECT_EQ(report["verdict"], "fail");
  // What fails is the leak, not the rig: its verdict passed, or (the machine loaded by the
  // tests beside it) was not judged or lost the balance, which is not what this test judges.
  const int rig_rc = report["run"]["rig_exit"].get<int>();
  EXPECT_TRUE(hil::test::verdict_not_about_the_plant(
      rig_rc, nlohmann::json::parse(hil::test::read_file(dir + "/rig.json"))))
      << log;
  bool slope_checked = false, growth_checked = false;
  for (const auto& c : report["checks"]) {
    if (c["name"] == "rig RSS slope") {
      slope_checked = true;
      EXPECT_EQ(c["result"], "fail") << c.dump();
      // 16 KiB/s is 57 600 KiB/h; allow for the loaded machine's sampling jitter.
      EXPECT_GT(c["measured"].get<double>(), 30000.0) << c.dump();
    }
    if (c["name"] == "rig RSS growth after warm-up") {
      growth_checked = true;
      EXPECT_EQ(c["result"], "fail") << c.dump();
    }
  }
  EXPECT_TRUE(slope_checked && growth_checked) << report["checks"].dump(2);
  EXPECT_NE(hil::test::read_file(dir + "/rig.txt").find("--debug-leak-kib-per-s: leaked"),
            std::string::npos);
}

TEST(SoakEndToEnd, ReportFromARecordedUnfinishedRun) {
  const std::string out = hil::test::make_temp_dir() + "/report";
  hil::test::Process soak(
      {HIL_SOAK, "report", "--from", std::string(HIL_SOAK_TEST_DATA) + "/recorded-partial", "--out",
       out, "--note", "machine under load"},
      out + ".log");
  // Unfinished: the clean-exit checks fail, so the verdict is FAIL (exit 1), but it reports.
  EXPECT_EQ(soak.wait(60s), 1) << hil::test::read_file(out + ".log");
  const std::string md = hil::test::read_file(out + "/soak-report.md");
  EXPECT_NE(md.find("partial record"), std::string::npos) << md;
  EXPECT_NE(md.find("machine under load"), std::string::npos);
  EXPECT_NE(md.find("| rig |"), std::string::npos);
}

TEST(SoakEndToEnd, BadConfigIsReported) {
  const std::string dir = hil::test::make_temp_dir();
  hil::test::Process soak(
      {HIL_SOAK, "report", "--from", std::string(HIL_SOAK_TEST_DATA) + "/recorded-partial",
       "--config", std::string(HIL_SOAK_TEST_DATA) + "/README.md", "--out", dir},
      dir + "/log");
  EXPECT_EQ(soak.wait(30s), 2);
  EXPECT_NE(hil::test::read_file(dir + "/log").find("README.md"), std::string::npos);
}

// Issue 15: a soak whose rig (or monitor) exits before the planned end stops the other process at
// once and reports FAIL; before, it waited 45 s for the monitor (and longer when the monitor kept
// seeing other rigs on the domain), with no report until then. Each of these must end within
// seconds (the rig's start-up alone takes ~1 s here); 30 s is the bound.
namespace {

struct EarlyRun {
  int rc = -1;
  double wall_s = 0;
  std::string log;
  nlohmann::json report;
};

EarlyRun run_until_early_exit(const std::string& config) {
  const std::string dir = hil::test::make_temp_dir() + "/run";
  const auto t0 = std::chrono::steady_clock::now();
  hil::test::Process soak({HIL_SOAK, "run", "--config", config, "--out", dir}, dir + ".log");
  EarlyRun r;
  r.rc = soak.wait(30s);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.log = hil::test::read_file(dir + ".log");
  if (fs::exists(dir + "/soak-report.json")) {
    r.report = nlohmann::json::parse(hil::test::read_file(dir + "/soak-report.json"));
  }
  return r;
}

const nlohmann::json& check_named(const nlohmann::json& report, const std::string& name) {
  for (const auto& c : report["checks"]) {
    if (c["name"] == name) return c;
  }
  throw std::runtime_error("no check " + name);
}

}  // namespace

TEST(SoakEndToEnd, ARigThatFailsAtStartUpEndsTheSoakAtOnce) {
  const EarlyRun r = run_until_early_exit(HIL_SOAK_RIG_FAILS_CONFIG);
  ASSERT_NE(r.rc, -1) << "hil-soak still running after 30 s\n" << r.log;
  EXPECT_EQ(r.rc, 1) << r.log;
  EXPECT_LT(r.wall_s, 15.0) << r.log;
  ASSERT_TRUE(r.report.is_object()) << r.log;
  EXPECT_EQ(r.report["verdict"], "fail");
  const auto& e = r.report["run"]["early_exit"];
  EXPECT_EQ(e["process"], "rig") << e;
  EXPECT_EQ(e["reason"], "rig exited early with status 2") << e;
  EXPECT_NE(e["output_tail"].dump().find("no-such-plant.toml"), std::string::npos) << e;
  EXPECT_EQ(check_named(r.report, "ran to the planned end")["result"], "fail");
  EXPECT_NE(r.log.find("rig exited early with status 2"), std::string::npos) << r.log;
}

TEST(SoakEndToEnd, ARigGivenItsOwnDurationEndsTheSoakAtOnce) {
  const EarlyRun r = run_until_early_exit(HIL_SOAK_RIG_DURATION_CONFIG);
  ASSERT_NE(r.rc, -1) << "hil-soak still running after 30 s\n" << r.log;
  EXPECT_EQ(r.rc, 1) << r.log;
  EXPECT_LT(r.wall_s, 15.0) << r.log;
  ASSERT_TRUE(r.report.is_object()) << r.log;
  EXPECT_EQ(r.report["verdict"], "fail");
  EXPECT_EQ(r.report["run"]["early_exit"]["process"], "rig");
  EXPECT_NE(r.report["run"]["early_exit"]["reason"].get<std::string>().find("rig exited early"),
            std::string::npos);
  EXPECT_EQ(check_named(r.report, "ran to the planned end")["result"], "fail");
}

TEST(SoakEndToEnd, AMonitorThatFailsAtStartUpStopsTheRig) {
  const EarlyRun r = run_until_early_exit(HIL_SOAK_MONITOR_FAILS_CONFIG);
  ASSERT_NE(r.rc, -1) << "hil-soak still running after 30 s\n" << r.log;
  EXPECT_EQ(r.rc, 1) << r.log;
  EXPECT_LT(r.wall_s, 20.0) << r.log;
  ASSERT_TRUE(r.report.is_object()) << r.log;
  EXPECT_EQ(r.report["verdict"], "fail");
  EXPECT_EQ(r.report["run"]["early_exit"]["reason"], "monitor exited early with status 2");
  EXPECT_EQ(check_named(r.report, "ran to the planned end")["result"], "fail");
}

namespace {

// A copy of the recorded partial run with `file` replaced by `text`.
std::string recorded_with(const std::string& file, const std::string& text, bool append = false) {
  const std::string dir = hil::test::make_temp_dir() + "/run";
  fs::copy(std::string(HIL_SOAK_TEST_DATA) + "/recorded-partial", dir, fs::copy_options::recursive);
  std::ofstream(dir + "/" + file, append ? std::ios::app : std::ios::trunc) << text;
  return dir;
}

}  // namespace

// `hil-soak report` on a rig.json whose fields have the wrong types said PASS (the figures fell
// back to the monitor lines); now it is bad input (exit 2) naming the file, the key and the type.
TEST(SoakEndToEnd, ReportOnARigJsonWithWrongTypesIsANamedError) {
  const std::string dir = recorded_with(
      "rig.json",
      R"({"loop": {"cycles": "300000", "overruns": "0"}, "link": {"frames_bad": "0"}})");
  hil::test::Process soak({HIL_SOAK, "report", "--from", dir, "--out", dir + "/r"}, dir + ".log");
  EXPECT_EQ(soak.wait(60s), 2);
  const std::string log = hil::test::read_file(dir + ".log");
  EXPECT_NE(log.find(dir + "/rig.json: key /loop/cycles: expected a number, found string"),
            std::string::npos)
      << log;
}

// The fuzzed monitor line ("[" and 30 000 characters, no "]") crashed `hil-soak report` (stack
// overflow in std::regex at -O2); the release binary reads it as a non-monitor line.
TEST(SoakEndToEnd, ReportSurvivesAnUnclosedBracketLine) {
  const std::string dir = recorded_with("monitor.txt", "[" + std::string(30000, 'x') + "\n", true);
  hil::test::Process soak({HIL_SOAK, "report", "--from", dir, "--out", dir + "/r"}, dir + ".log");
  EXPECT_EQ(soak.wait(60s), 1) << hil::test::read_file(dir + ".log");  // partial record: FAIL
  EXPECT_TRUE(fs::exists(dir + "/r/soak-report.md"));
}

// A numeric field that does not parse names the file, the line and the field (was: "stoi").
TEST(SoakEndToEnd, ReportNamesTheLineOfABadExitStatus) {
  const std::string dir = recorded_with("rig.txt", "rig exit 99999999999\n", true);
  hil::test::Process soak({HIL_SOAK, "report", "--from", dir, "--out", dir + "/r"}, dir + ".log");
  EXPECT_EQ(soak.wait(60s), 2);
  const std::string log = hil::test::read_file(dir + ".log");
  EXPECT_NE(log.find("rig.txt:41: rig exit status: not an int: '99999999999'"), std::string::npos)
      << log;
}
