// Deadline checks: strict TOML loading (errors name file, key and allowed range) and the verdicts
// on timing and link statistics samples.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "hil/monitor/deadline_checks.hpp"
#include "hil/monitor/untrusted_text.hpp"

namespace {

using hil::monitor::ChecksConfig;
using hil::monitor::DeadlineChecker;
using hil::monitor::LinkStatisticsSample;
using hil::monitor::load_checks_config;
using hil::monitor::TimingStatisticsSample;

std::string write_toml(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("checks-" + std::to_string(::getpid()) + "-" + name + ".toml"))
                               .string();
  std::ofstream(path) << text;
  return path;
}

std::string load_error(const std::string& name, const std::string& text) {
  const std::string path = write_toml(name, text);
  try {
    load_checks_config(path);
  } catch (const std::runtime_error& e) {
    std::filesystem::remove(path);
    return e.what();
  }
  std::filesystem::remove(path);
  return "";
}

constexpr int64_t kSecond = 1'000'000'000;

LinkStatisticsSample link_sample(const char* rig, int64_t t_ns) {
  LinkStatisticsSample s;
  hil::monitor::set_fixed(s.rig_name, rig);
  s.rig_time_ns = t_ns;
  s.interval_ns = kSecond;
  s.actuator_frames = 1000;
  s.actuator_frames_interval = 200;
  s.dut_latency_count = 200;
  s.dut_latency_p50_ns = 500'000;
  s.dut_latency_p99_ns = 1'000'000;
  s.dut_latency_max_ns = 1'200'000;
  s.dut_period_count = 199;
  s.dut_period_min_ns = 4'800'000;
  s.dut_period_p01_ns = 4'900'000;
  s.dut_period_p50_ns = 5'000'000;
  s.dut_period_p99_ns = 5'100'000;
  s.dut_period_max_ns = 5'200'000;
  return s;
}

ChecksConfig all_checks() {
  ChecksConfig c;
  c.grace_s = 2;
  c.max_overruns_per_s = 3;
  c.dut_response = ChecksConfig::DutResponse{"p99", 2.0};
  c.dut_period = ChecksConfig::DutPeriod{5.0, 0.5, 1.5};
  c.frame_loss = ChecksConfig::FrameLoss{0.01, 100};
  return c;
}

TEST(ChecksConfig, ShippedFileLoads) {
  const ChecksConfig c = load_checks_config(HIL_SOURCE_DIR "/config/monitor-checks.toml");
  ASSERT_TRUE(c.max_overruns_per_s.has_value());
  ASSERT_TRUE(c.dut_response.has_value());
  EXPECT_EQ(c.dut_response->statistic, "p99");
  EXPECT_DOUBLE_EQ(c.dut_response->deadline_ms, 2.0);
  ASSERT_TRUE(c.dut_period.has_value());
  EXPECT_DOUBLE_EQ(c.dut_period->expected_ms, 5.0);
  ASSERT_TRUE(c.frame_loss.has_value());
  EXPECT_EQ(c.frame_loss->min_frames, 100u);
}

TEST(ChecksConfig, SectionsAreOptionalAndCanBeDisabled) {
  const std::string path =
      write_toml("optional", "[dut_response]\nenabled = false\ndeadline_ms = 1\n");
  const ChecksConfig c = load_checks_config(path);
  std::filesystem::remove(path);
  EXPECT_FALSE(c.dut_response.has_value());
  EXPECT_FALSE(c.max_overruns_per_s.has_value());
  EXPECT_DOUBLE_EQ(c.grace_s, 2.0);
}

TEST(ChecksConfig, ErrorsNameFileKeyAndAllowedRange) {
  std::string e = load_error("range", "[dut_response]\ndeadline_ms = -3\n");
  EXPECT_NE(e.find("checks-"), std::string::npos) << e;  // the file
  EXPECT_NE(e.find("dut_response.deadline_ms = -3: out of range; allowed (0, 10000]"),
            std::string::npos)
      << e;
  e = load_error("unknown-key", "[dut_response]\ndeadline_msx = 3\n");
  EXPECT_NE(e.find("dut_response.deadline_msx: unknown key; allowed keys in [dut_response]"),
            std::string::npos)
      << e;
  e = load_error("unknown-section", "[dut]\nx = 1\n");
  EXPECT_NE(e.find("dut: unknown section; allowed [checks], [loop]"), std::string::npos) << e;
  e = load_error("type", "[loop]\nmax_overruns_per_s = 1.5\n");
  EXPECT_NE(e.find("loop.max_overruns_per_s = 1.5: wrong type (float); allowed integer in [0, "),
            std::string::npos)
      << e;
  e = load_error("missing", "[dut_period]\ntolerance_ms = 1\n");
  EXPECT_NE(e.find("dut_period.expected_ms: missing required key; allowed (0, 10000]"),
            std::string::npos)
      << e;
  e = load_error("choice", "[dut_response]\nstatistic = \"p90\"\ndeadline_ms = 1\n");
  EXPECT_NE(e.find("dut_response.statistic = \"p90\": unknown value; allowed"), std::string::npos)
      << e;
  e = load_error("nothing", "[dut_period]\nexpected_ms = 5\n");
  EXPECT_NE(e.find("dut_period: nothing to check"), std::string::npos) << e;
  e = load_error("ratio", "[frame_loss]\nmax_ratio = 1.5\n");
  EXPECT_NE(e.find("frame_loss.max_ratio = 1.5: out of range; allowed [0, 1]"), std::string::npos)
      << e;
  e = load_error("syntax", "[loop\n");
  EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
  e = load_error("nan", "[dut_response]\ndeadline_ms = nan\n");
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
}

// Issue 15 (fuzzing): inputs that broke a header-only toml++ 3.3.0 with assertions; with the
// shipped library they are a syntax error naming the file.
TEST(ChecksConfig, InputsThatBrokeHeaderOnlyTomlPlusPlusNameTheFile) {
  for (const std::string& text : {std::string("\xCA\xA4"), std::string("[\n")}) {
    const std::string e = load_error("tomlpp", text);
    EXPECT_NE(e.find("checks-"), std::string::npos) << e;
    EXPECT_NE(e.find("tomlpp.toml: line 1, column "), std::string::npos) << e;
    EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
  }
}

TEST(DeadlineChecker, CleanIntervalsPassAndGraceIsNotJudged) {
  DeadlineChecker c(all_checks());
  // A terrible first interval inside the grace period does not count.
  LinkStatisticsSample bad = link_sample("r", 0);
  bad.dut_latency_p99_ns = 50'000'000;
  EXPECT_TRUE(c.on_link(bad).empty());
  EXPECT_EQ(c.intervals_checked(), 0u);
  for (int i = 2; i < 6; ++i) EXPECT_TRUE(c.on_link(link_sample("r", i * kSecond)).empty());
  EXPECT_FALSE(c.any_failed());
  EXPECT_EQ(c.intervals_checked(), 4u);
  const auto j = c.report_json();
  EXPECT_EQ(j["rigs"]["r"]["dut_response"]["evaluated"], 4u);
  EXPECT_EQ(j["rigs"]["r"]["dut_response"]["passed"], true);
}

TEST(DeadlineChecker, LateAnswerIsADeadlineMiss) {
  DeadlineChecker c(all_checks());
  c.on_link(link_sample("r", 0));
  LinkStatisticsSample late = link_sample("r", 3 * kSecond);
  late.dut_latency_p99_ns = 4'500'000;
  const auto v = c.on_link(late);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].check, "dut_response");
  EXPECT_EQ(v[0].event_kind, "deadline_miss");
  EXPECT_DOUBLE_EQ(v[0].value, 4.5);
  EXPECT_DOUBLE_EQ(v[0].limit, 2.0);
  EXPECT_NE(v[0].text.find("p99 4.500 ms > deadline 2.000 ms"), std::string::npos) << v[0].text;
  EXPECT_TRUE(c.any_failed());
}

TEST(DeadlineChecker, NoAnswerAfterTheFirstIsADeadlineMissButNotBeforeIt) {
  DeadlineChecker c(all_checks());
  c.on_link(link_sample("r", 0));
  LinkStatisticsSample before = link_sample("r", 3 * kSecond);
  before.actuator_frames = 0;
  before.dut_latency_count = 0;
  before.dut_period_count = 0;
  before.actuator_frames_interval = 0;
  EXPECT_TRUE(c.on_link(before).empty());
  LinkStatisticsSample silent = before;
  silent.rig_time_ns = 4 * kSecond;
  silent.actuator_frames = 500;
  const auto v = c.on_link(silent);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].check, "dut_response");
}

TEST(DeadlineChecker, SkippedPeriodsRaiseTheMeanPeriodAndTheJitter) {
  DeadlineChecker c(all_checks());
  c.on_link(link_sample("r", 0));
  // Every 4th period skipped: 150 frames in 1 s (mean 6.67 ms), a quarter of the gaps 10 ms.
  LinkStatisticsSample skip = link_sample("r", 3 * kSecond);
  skip.actuator_frames_interval = 150;
  skip.dut_period_p99_ns = 10'000'000;
  skip.dut_period_max_ns = 10'050'000;
  auto v = c.on_link(skip);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].check, "dut_period");
  EXPECT_NEAR(v[0].value, 1000.0 / 150.0 - 5.0, 1e-9);
  EXPECT_EQ(v[1].check, "dut_jitter");
  EXPECT_DOUBLE_EQ(v[1].value, 5.0);
  // One host outlier in the interval (max 12 ms) moves neither the mean nor p99.
  LinkStatisticsSample outlier = link_sample("r", 4 * kSecond);
  outlier.dut_period_max_ns = 12'000'000;
  EXPECT_TRUE(c.on_link(outlier).empty());
  // A DUT running early (p1 at 2 ms) is jitter too.
  LinkStatisticsSample early = link_sample("r", 5 * kSecond);
  early.dut_period_p01_ns = 2'000'000;
  v = c.on_link(early);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].check, "dut_jitter");
  EXPECT_DOUBLE_EQ(v[0].value, 3.0);
}

TEST(DeadlineChecker, FrameLossIsAFaultAndSmallIntervalsAreNotJudged) {
  DeadlineChecker c(all_checks());
  c.on_link(link_sample("r", 0));
  LinkStatisticsSample lossy = link_sample("r", 3 * kSecond);
  lossy.actuator_lost_interval = 4;
  lossy.frames_bad_interval = 1;
  auto v = c.on_link(lossy);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].check, "frame_loss");
  EXPECT_EQ(v[0].event_kind, "fault");
  EXPECT_NEAR(v[0].value, 5.0 / 205.0, 1e-12);
  LinkStatisticsSample few = link_sample("r", 4 * kSecond);
  few.interval_ns = kSecond / 4;  // 50 frames in 250 ms: the period is fine
  few.actuator_frames_interval = 50;
  few.actuator_lost_interval = 40;
  few.frames_bad_interval = 0;
  v = c.on_link(few);
  EXPECT_TRUE(v.empty());  // 90 < min_frames 100
}

TEST(DeadlineChecker, LoopOverrunBudgetPerInterval) {
  DeadlineChecker c(all_checks());
  TimingStatisticsSample t;
  hil::monitor::set_fixed(t.rig_name, "r");
  t.interval_ns = kSecond;
  t.rig_time_ns = 0;
  t.overruns_interval = 100;
  EXPECT_TRUE(c.on_timing(t).empty());  // grace
  t.rig_time_ns = 3 * kSecond;
  t.overruns_interval = 3;
  EXPECT_TRUE(c.on_timing(t).empty());  // at the budget
  t.rig_time_ns = 4 * kSecond;
  t.overruns_interval = 4;
  const auto v = c.on_timing(t);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].check, "loop_overruns");
  EXPECT_EQ(v[0].event_kind, "deadline_miss");
}

TEST(DeadlineChecker, RigsAreJudgedSeparately) {
  DeadlineChecker c(all_checks());
  c.on_link(link_sample("a", 0));
  c.on_link(link_sample("b", 10 * kSecond));
  LinkStatisticsSample late = link_sample("b", 11 * kSecond);  // still in b's grace
  late.dut_latency_p99_ns = 9'000'000;
  EXPECT_TRUE(c.on_link(late).empty());
  late.rig_time_ns = 12 * kSecond;
  const auto v = c.on_link(late);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].rig, "b");
  const auto j = c.report_json();
  EXPECT_FALSE(j["rigs"].contains("a") && j["rigs"]["a"].contains("dut_response") &&
               j["rigs"]["a"]["dut_response"]["violations"] != 0u);
  EXPECT_EQ(j["rigs"]["b"]["dut_response"]["violations"], 1u);
}

}  // namespace

// Issue 15 (fuzzing): everything in a sample comes over DDS unchecked.
TEST(DeadlineChecker, ANonUtf8RigNameStillGivesAReport) {
  DeadlineChecker c(all_checks());
  // The name as a rig (or anything on the domain) may send it: a lone 0xCA, a truncated
  // sequence and 0xFF.
  const char name[] = "rig\xCA-\xE2\x82\xFF";
  for (int i = 0; i < 4; ++i) c.on_link(link_sample(name, i * kSecond));
  std::string dumped;
  ASSERT_NO_THROW(dumped = c.report_json().dump());  // was json type_error 316
  // Byte by byte: each of E2 82 FF is replaced (E2 82 starts a sequence that FF breaks).
  EXPECT_NE(dumped.find("\"rig\xEF\xBF\xBD-\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD\""),
            std::string::npos)
      << dumped;
  EXPECT_EQ(hil::monitor::valid_utf8("ok \xC3\xA9 \xF0\x9F\x98\x80"),
            "ok \xC3\xA9 \xF0\x9F\x98\x80");
  EXPECT_EQ(hil::monitor::valid_utf8("\xC0\xAF"), "\xEF\xBF\xBD\xEF\xBF\xBD");  // overlong '/'
  EXPECT_EQ(hil::monitor::valid_utf8("\xED\xA0\x80"),
            "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // a surrogate
}

TEST(DeadlineChecker, ExtremeRigTimesDoNotOverflowTheGraceTest) {
  DeadlineChecker c(all_checks());
  // INT64_MIN first, then INT64_MAX: the difference overflowed int64 (UB); it saturates now,
  // so the second sample is far past the grace period and judged.
  EXPECT_TRUE(c.on_link(link_sample("r", std::numeric_limits<int64_t>::min())).empty());
  c.on_link(link_sample("r", std::numeric_limits<int64_t>::max()));
  EXPECT_EQ(c.intervals_checked(), 1u);
  // And backwards: a time before the first is inside the grace period, not judged.
  DeadlineChecker back(all_checks());
  back.on_link(link_sample("r", std::numeric_limits<int64_t>::max()));
  back.on_link(link_sample("r", std::numeric_limits<int64_t>::min()));
  EXPECT_EQ(back.intervals_checked(), 0u);
}

TEST(DeadlineChecker, FrameLossCountersSaturateInsteadOfWrapping) {
  DeadlineChecker c(all_checks());
  c.on_link(link_sample("r", 0));
  LinkStatisticsSample s = link_sample("r", 10 * kSecond);
  s.actuator_lost_interval = std::numeric_limits<uint64_t>::max();
  s.frames_bad_interval = 2;  // lost + bad wrapped to 1: a loss of 1 in 201 frames
  const auto v = c.on_link(s);
  const auto j = c.report_json();
  EXPECT_EQ(j["rigs"]["r"]["frame_loss"]["violations"], 1u) << j.dump();
  EXPECT_DOUBLE_EQ(j["rigs"]["r"]["frame_loss"]["worst"].get<double>(), 1.0);
}
