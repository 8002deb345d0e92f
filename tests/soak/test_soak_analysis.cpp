#include <gtest/gtest.h>

#include <cmath>

#include "hil/soak/soak_analysis.hpp"
#include "hil/soak/soak_config.hpp"

using namespace hil::soak;

namespace {

// A finished two-hour record sampled every 10 s; the rig's RSS grows by `rig_leak_kib_per_h`.
SoakRecord synthetic(double rig_leak_kib_per_h, double fd_jump_at_s = -1) {
  SoakRecord r;
  r.dir = "synthetic";
  for (const char* n : {"rig", "monitor", "firmware"}) r.processes.push_back({n, {}, {}, {}});
  for (int i = 0; i <= 720; ++i) {
    const double t = i * 10.0;
    const double start_up = t < 30 ? 40000 : 0;  // start-up growth inside the warm-up
    r.processes[0].t_s.push_back(t);
    r.processes[0].rss_kib.push_back(128000 - start_up + rig_leak_kib_per_h * t / 3600.0);
    r.processes[0].fds.push_back(fd_jump_at_s >= 0 && t >= fd_jump_at_s ? 12 : 11);
    r.processes[1].t_s.push_back(t);
    r.processes[1].rss_kib.push_back(8300 + (i % 2) * 4);  // page-sized noise, no trend
    r.processes[1].fds.push_back(11);
    r.processes[2].t_s.push_back(t);
    r.processes[2].rss_kib.push_back(6048);
    r.processes[2].fds.push_back(9);
  }
  for (int s = 0; s < 7200; ++s) {
    MonitorSecond m;
    m.t_s = s + 1;
    m.rate_hz = 1000;
    m.wakeup_max_us = 100 + (s % 100);
    m.overruns_total = s / 10;
    m.frames_sent = 1000.0 * (s + 1);
    m.frames_received = 200.0 * (s + 1);
    m.dut_latency_us = 300;
    m.dut_alive = true;
    r.seconds.push_back(m);
  }
  r.logs = {{"rig.txt", 2000, 20}, {"monitor.txt", 7200.0 * 150, 7200}};
  r.rig_exit = 0;
  r.monitor_exit = 0;
  r.rig_report = {
      {"rig", {{"loop_rate_hz", 10000.0}}},
      {"loop", {{"cycles", 72000000.0}, {"overruns", 720.0}}},
      {"link", {{"frames_sent", 7200000.0}, {"frames_received", 1440000.0}, {"frames_bad", 0.0}}},
      {"telemetry", {{"queue_drops", 0.0}, {"publish_errors", 0.0}}}};
  r.duration_s = 7200;
  return r;
}

SoakConfig thresholds() {
  SoakConfig c;
  c.analysis.warmup_s = 60;
  c.analysis.interval_s = 600;
  c.thresholds.rss_slope_kib_per_h_max = 256;
  c.thresholds.fd_growth_max = 0;
  c.thresholds.overrun_fraction_max = 0.01;
  c.thresholds.link_bad_frames_max = 0;
  c.thresholds.log_bytes_per_h_max = 1e6;
  return c;
}

const nlohmann::json& check(const nlohmann::json& a, const std::string& name) {
  for (const auto& c : a["checks"]) {
    if (c["name"] == name) return c;
  }
  throw std::runtime_error("no check " + name);
}

}  // namespace

TEST(SoakAnalysis, FlatRecordPassesAndStartUpGrowthIsNotALeak) {
  const auto a = analyse_soak(synthetic(0), thresholds());
  EXPECT_EQ(a["verdict"], "pass") << a["checks"].dump(2);
  EXPECT_NEAR(a["processes"][0]["rss_slope_kib_per_h"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(a["processes"][1]["rss_slope_kib_per_h"].get<double>(), 0.0, 1.0);
  EXPECT_EQ(a["intervals"].size(), 12u);
  EXPECT_DOUBLE_EQ(a["timing"]["overrun_fraction"].get<double>(), 1e-5);
  EXPECT_EQ(check(a, "wake-up latency max")["result"], "not checked");
}

TEST(SoakAnalysis, ALeakFailsWithItsSlope) {
  const auto a = analyse_soak(synthetic(1024), thresholds());
  EXPECT_EQ(a["verdict"], "fail");
  EXPECT_NEAR(a["processes"][0]["rss_slope_kib_per_h"].get<double>(), 1024.0, 1e-6);
  EXPECT_EQ(check(a, "rig RSS slope")["result"], "fail");
  EXPECT_EQ(check(a, "monitor RSS slope")["result"], "pass");
}

TEST(SoakAnalysis, AnFdLeakFails) {
  const auto a = analyse_soak(synthetic(0, 3600), thresholds());
  EXPECT_EQ(check(a, "rig fd growth after warm-up")["result"], "fail");
  EXPECT_EQ(a["verdict"], "fail");
}

TEST(SoakAnalysis, LogVolumeProjectsTo24Hours) {
  auto c = thresholds();
  c.analysis.journal_overhead_bytes_per_line = 100;
  const auto a = analyse_soak(synthetic(0), c);
  const double bytes_per_h = (2000.0 + 7200.0 * 150) / 2.0;
  EXPECT_NEAR(a["logs"]["bytes_per_h"].get<double>(), bytes_per_h, 1e-6);
  EXPECT_NEAR(a["logs"]["text_bytes_24h"].get<double>(), 24 * bytes_per_h, 1e-3);
  EXPECT_NEAR(a["logs"]["journal_bytes_24h_estimate"].get<double>(),
              24 * (bytes_per_h + (20.0 + 7200.0) / 2.0 * 100), 1e-3);
  EXPECT_EQ(check(a, "log volume")["result"], "pass");
}

TEST(SoakAnalysis, PartialRecordIsMarkedAndFailsTheCleanExitCheck) {
  SoakRecord r = synthetic(0);
  r.rig_report = nullptr;
  r.rig_exit.reset();
  auto c = thresholds();
  const auto a = analyse_soak(r, c);
  EXPECT_FALSE(a["run"]["complete"].get<bool>());
  EXPECT_TRUE(a["timing"]["cycles_estimated"].get<bool>());
  EXPECT_EQ(a["verdict"], "fail");  // require_clean_exit
  c.thresholds.require_clean_exit = false;
  EXPECT_EQ(analyse_soak(r, c)["verdict"], "pass");
  const std::string md = report_markdown(a, "trends.svg");
  EXPECT_NE(md.find("partial record"), std::string::npos);
  EXPECT_NE(md.find("![trends](trends.svg)"), std::string::npos);
}

// The CI soak's own thresholds (config/soak-ci.toml) on a record shaped like its run: 300 s sampled
// every 5 s, start-up growth inside the warm-up and page-sized (4 KiB) RSS noise afterwards. A
// process leaking 1 MiB/h must fail the verdict; the same record without the leak must pass.
namespace {

SoakRecord ci_shaped(int leaking_process, double leak_kib_per_h) {
  SoakRecord r = synthetic(0);
  const double base[] = {133000, 24000, 6068};
  for (std::size_t p = 0; p < r.processes.size(); ++p) {
    ResourceSeries& s = r.processes[p];
    s.t_s.clear();
    s.rss_kib.clear();
    s.fds.clear();
    for (int i = 0; i <= 60; ++i) {
      const double t = i * 5.0;
      const double start_up = t < 40 ? 30000 * (40 - t) / 40 : 0;  // ends inside the warm-up
      const double noise = (i % 7 == 3) ? 4 : 0;                   // a page now and then
      const double leak = static_cast<int>(p) == leaking_process ? leak_kib_per_h * t / 3600 : 0;
      s.t_s.push_back(t);
      // RSS moves in whole pages.
      s.rss_kib.push_back(4 * std::floor((base[p] - start_up + noise + leak) / 4));
      s.fds.push_back(11);
    }
  }
  r.seconds.resize(300);
  r.duration_s = 300;
  return r;
}

}  // namespace

TEST(SoakAnalysis, CiThresholdsFailALeakOfOneMebibytePerHourInAnyProcess) {
  const SoakConfig cfg = load_soak_config(HIL_SOAK_CI_CONFIG);
  ASSERT_TRUE(cfg.thresholds.rss_slope_kib_per_h_max.has_value());
  const auto flat = analyse_soak(ci_shaped(-1, 0), cfg);
  for (const char* n : {"rig", "monitor", "firmware"}) {
    EXPECT_EQ(check(flat, std::string(n) + " RSS slope")["result"], "pass") << flat["processes"];
    EXPECT_EQ(check(flat, std::string(n) + " RSS growth after warm-up")["result"], "pass");
  }
  const char* names[] = {"rig", "monitor", "firmware"};
  for (int p = 0; p < 3; ++p) {
    const auto leaking = analyse_soak(ci_shaped(p, 1024), cfg);
    EXPECT_EQ(leaking["verdict"], "fail") << names[p];
    EXPECT_EQ(check(leaking, std::string(names[p]) + " RSS slope")["result"], "fail")
        << leaking["processes"][p];
  }
}

// One bounded step after the warm-up (a high-water mark reached once, here 100 KiB at 90 s) is not
// a sustained slope; the growth check still reports it. A leak grows in both halves and fails.
TEST(SoakAnalysis, ASingleStepIsNotASustainedSlopeButALeakIs) {
  const SoakConfig cfg = load_soak_config(HIL_SOAK_CI_CONFIG);
  SoakRecord r = ci_shaped(-1, 0);
  for (std::size_t i = 0; i < r.processes[0].t_s.size(); ++i) {
    if (r.processes[0].t_s[i] >= 90) r.processes[0].rss_kib[i] += 100;
  }
  const auto step = analyse_soak(r, cfg);
  EXPECT_GT(step["processes"][0]["rss_slope_kib_per_h"].get<double>(), 512.0);
  EXPECT_EQ(check(step, "rig RSS slope")["result"], "pass") << step["processes"][0];
  EXPECT_DOUBLE_EQ(check(step, "rig RSS growth after warm-up")["measured"].get<double>(), 100.0);
  // The same step on top of a 1 MiB/h leak: the leak still fails.
  SoakRecord l = ci_shaped(0, 1024);
  for (std::size_t i = 0; i < l.processes[0].t_s.size(); ++i) {
    if (l.processes[0].t_s[i] >= 90) l.processes[0].rss_kib[i] += 100;
  }
  EXPECT_EQ(check(analyse_soak(l, cfg), "rig RSS slope")["result"], "fail");
  // Larger steps fail on growth (limit 256 KiB).
  for (std::size_t i = 0; i < r.processes[0].t_s.size(); ++i) {
    if (r.processes[0].t_s[i] >= 200) r.processes[0].rss_kib[i] += 300;
  }
  EXPECT_EQ(check(analyse_soak(r, cfg), "rig RSS growth after warm-up")["result"], "fail");
}

// Issue 15: a check that could not be judged never counts as passed.

// A 30 s run with config/soak-ci.toml (warm-up 60 s): no sample after the warm-up, so the nine
// memory and fd checks cannot be judged; the verdict was PASS, it is NOT JUDGED (exit 3).
TEST(SoakAnalysis, ThirtySecondsWithTheCiConfigIsNotJudged) {
  const SoakConfig cfg = load_soak_config(HIL_SOAK_CI_CONFIG);
  SoakRecord r = ci_shaped(-1, 0);
  for (auto& p : r.processes) {
    while (!p.t_s.empty() && p.t_s.back() > 30) {
      p.t_s.pop_back();
      p.rss_kib.pop_back();
      p.fds.pop_back();
    }
  }
  r.seconds.resize(30);
  r.duration_s = 30;
  r.logs = {{"rig.txt", 2000, 20}, {"monitor.txt", 30 * 150, 30}};
  const auto a = analyse_soak(r, cfg);
  int not_judged = 0;
  for (const auto& c : a["checks"]) {
    const std::string n = c["name"].get<std::string>();
    if (n.find("RSS") != std::string::npos || n.find("fd growth") != std::string::npos) {
      EXPECT_EQ(c["result"], "not judged") << c.dump();
      EXPECT_NE(c["reason"].get<std::string>().find("no sample after the 60 s warm-up"),
                std::string::npos)
          << c.dump();
      ++not_judged;
    } else {
      EXPECT_NE(c["result"], "fail") << c.dump();
    }
  }
  EXPECT_EQ(not_judged, 9);
  EXPECT_EQ(a["verdict"], "not judged");
  EXPECT_FALSE(soak_passed(a));
  EXPECT_EQ(soak_exit_code(a), 3);
  EXPECT_EQ(verdict_label(a), "NOT JUDGED");
  EXPECT_EQ(a["checks_summary"]["not_judged"], 9);
  const std::string md = report_markdown(a, "");
  EXPECT_NE(md.find("**Verdict: NOT JUDGED**"), std::string::npos) << md;
  EXPECT_NE(md.find("| rig RSS slope | – | ≤ 512 KiB/h | **NOT JUDGED**: no sample after the 60 s "
                    "warm-up"),
            std::string::npos)
      << md;
  // A failed check still makes it FAIL (exit 1), not merely not judged.
  r.rig_exit = 6;
  const auto failed = analyse_soak(r, cfg);
  EXPECT_EQ(failed["verdict"], "fail");
  EXPECT_EQ(soak_exit_code(failed), 1);
}

TEST(SoakAnalysis, NothingJudgedIsNeverPass) {
  SoakConfig none;  // no thresholds
  none.thresholds.require_clean_exit = false;
  const auto a = analyse_soak(synthetic(0), none);
  EXPECT_EQ(a["verdict"], "not judged");
  EXPECT_EQ(soak_exit_code(a), 3);
  EXPECT_NE(a["verdict_reasons"].dump().find("nothing was judged"), std::string::npos);
  // An empty record with the usual thresholds: nothing measured the loop, the link or telemetry;
  // those checks are not judged instead of passing on zeros.
  SoakRecord empty;
  empty.dir = "empty";
  for (const char* n : {"rig", "monitor", "firmware"}) empty.processes.push_back({n, {}, {}, {}});
  auto c = thresholds();
  c.thresholds.require_clean_exit = false;
  c.thresholds.telemetry_missing_max = 0;
  const auto e = analyse_soak(empty, c);
  EXPECT_EQ(e["verdict"], "not judged") << e["checks"].dump(2);
  for (const char* n : {"overrun fraction", "link bad frames", "telemetry samples missing",
                        "log volume", "rig RSS slope"}) {
    EXPECT_EQ(check(e, n)["result"], "not judged") << n;
  }
  EXPECT_EQ(check(e, "rig RSS slope")["reason"], "no sample of this process in resources.csv");
}

namespace {

std::string analysis_error(const SoakRecord& r) {
  try {
    analyse_soak(r, thresholds());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// rig.json with wrong field types fell back to other figures (or to nothing) and said PASS; now it
// is an error naming the file, the key and the expected type.
TEST(SoakAnalysis, WrongTypesInTheReportsAreNamedErrors) {
  SoakRecord r = synthetic(0);
  r.dir = "/runs/x";
  r.rig_report["loop"]["cycles"] = "72000000";
  std::string e = analysis_error(r);
  EXPECT_NE(e.find("/runs/x/rig.json: key /loop/cycles: expected a number, found string"),
            std::string::npos)
      << e;
  r = synthetic(0);
  r.rig_report["link"] = "none";
  e = analysis_error(r);
  EXPECT_NE(e.find("rig.json: key /link: expected an object, found string"), std::string::npos)
      << e;
  r = synthetic(0);
  r.rig_report["heap"] = {{"reserve_bytes", "lots"}};
  e = analysis_error(r);
  EXPECT_NE(e.find("rig.json: key /heap/reserve_bytes: expected a number"), std::string::npos) << e;
  r = synthetic(0);
  r.rig_report = nlohmann::json::array();
  EXPECT_NE(analysis_error(r).find("rig.json: expected a JSON object, found array"),
            std::string::npos)
      << analysis_error(r);
  r = synthetic(0);
  r.monitor_report = {{"rigs", {{"soak", {{"missing_samples", true}}}}}};
  e = analysis_error(r);
  EXPECT_NE(
      e.find("monitor.json: key /rigs/soak/missing_samples: expected a number, found boolean"),
      std::string::npos)
      << e;
  r = synthetic(0);
  r.run_info = {{"early_exit", {{"reason", 3}}}};
  e = analysis_error(r);
  EXPECT_NE(e.find("run.json: key /early_exit/reason: expected a string"), std::string::npos) << e;
  // null is "absent" (a NaN is written as null), not a wrong type.
  r = synthetic(0);
  r.rig_report["loop"]["skipped_periods"] = nullptr;
  EXPECT_EQ(analysis_error(r), "");
}

// A child that exited before the planned end (run.json "early_exit") fails the verdict, with the
// reason and its output tail in the report.
TEST(SoakAnalysis, AnEarlyExitFailsTheVerdict) {
  SoakRecord r = synthetic(0);
  r.run_info = {{"early_exit", nullptr}};
  EXPECT_EQ(check(analyse_soak(r, thresholds()), "ran to the planned end")["result"], "pass");
  r.run_info = {{"early_exit",
                 {{"process", "rig"},
                  {"status", 2},
                  {"after_s", 0.3},
                  {"planned_s", 60},
                  {"reason", "rig exited early with status 2"},
                  {"output_file", "rig.txt"},
                  {"output_tail", {"--plant-config: File does not exist: /x.toml"}}}}};
  const auto a = analyse_soak(r, thresholds());
  EXPECT_EQ(a["verdict"], "fail");
  EXPECT_EQ(check(a, "ran to the planned end")["result"], "fail");
  EXPECT_EQ(a["verdict_reasons"][0], "ran to the planned end: no: rig exited early with status 2");
  const std::string md = report_markdown(a, "");
  EXPECT_NE(md.find("**rig exited early with status 2** (after 0.3 s of 60 s planned)"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("--plant-config: File does not exist: /x.toml"), std::string::npos) << md;
}
