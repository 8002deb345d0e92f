// hil-soak end to end: a 60 s soak with real rig, firmware and monitor processes; and the report
// from a recorded (unfinished) run directory.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "process.hpp"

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
  EXPECT_EQ(report["run"]["rig_exit"], 0) << log;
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
