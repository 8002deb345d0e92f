#include <gtest/gtest.h>

#include "hil/soak/soak_record.hpp"

using namespace hil::soak;

TEST(SoakRecord, ParsesAMonitorLine) {
  std::string rig;
  MonitorSecond s;
  ASSERT_TRUE(parse_monitor_line(
      "[soak] 1004.0 Hz seq 773 gaps 2 (5 missing) |x0| max 43.21 deg wake max 9986.4 us overruns "
      "462 frames s/r/bad 782/49/3 dut lat 305.7 us alive",
      rig, s));
  EXPECT_EQ(rig, "soak");
  EXPECT_DOUBLE_EQ(s.rate_hz, 1004.0);
  EXPECT_DOUBLE_EQ(s.gap_events_total, 2);
  EXPECT_DOUBLE_EQ(s.missing_total, 5);
  EXPECT_DOUBLE_EQ(s.wakeup_max_us, 9986.4);
  EXPECT_DOUBLE_EQ(s.overruns_total, 462);
  EXPECT_DOUBLE_EQ(s.frames_sent, 782);
  EXPECT_DOUBLE_EQ(s.frames_received, 49);
  EXPECT_DOUBLE_EQ(s.frames_bad, 3);
  EXPECT_DOUBLE_EQ(s.dut_latency_us, 305.7);
  EXPECT_TRUE(s.dut_alive);
}

TEST(SoakRecord, MissingValuesAndDeadDut) {
  std::string rig;
  MonitorSecond s;
  ASSERT_TRUE(parse_monitor_line(
      "[b1] 0.0 Hz seq 0 gaps 0 (0 missing) |x0| max - wake max - overruns 0 frames s/r/bad 0/0/0 "
      "dut lat - DEAD",
      rig, s));
  EXPECT_LT(s.wakeup_max_us, 0);
  EXPECT_LT(s.dut_latency_us, 0);
  EXPECT_FALSE(s.dut_alive);
  EXPECT_FALSE(parse_monitor_line("hil-monitor report: ended by end_of_run after 10.0 s", rig, s));
}

TEST(SoakRecord, ReadsAPartialRecordOfARealRun) {
  const auto r = load_soak_record(std::string(HIL_SOAK_TEST_DATA) + "/recorded-partial");
  ASSERT_EQ(r.processes.size(), 3u);
  EXPECT_EQ(r.processes[0].name, "rig");
  EXPECT_EQ(r.processes[0].t_s.size(), 7u);
  EXPECT_DOUBLE_EQ(r.processes[0].rss_kib[1], 128208);
  // The first row was written before the firmware existed: no firmware sample at t = 0.
  EXPECT_EQ(r.processes[2].t_s.size(), 6u);
  EXPECT_DOUBLE_EQ(r.processes[2].t_s.front(), 10);
  EXPECT_EQ(r.seconds.size(), 30u);
  EXPECT_TRUE(r.rig_report.is_null());  // empty rig.json: the run had not finished
  EXPECT_TRUE(r.monitor_report.is_null());
  EXPECT_FALSE(r.rig_exit.has_value());
  EXPECT_GT(r.dut_silent_events, 0);
  ASSERT_EQ(r.logs.size(), 2u);
  EXPECT_GT(r.logs[0].bytes, 1000);
  EXPECT_EQ(r.logs[1].lines, 30);
}

TEST(SoakRecord, MissingDirectoryIsAnError) {
  EXPECT_THROW(load_soak_record("/nonexistent/soak"), std::runtime_error);
}
