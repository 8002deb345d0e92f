#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "hil/soak/soak_record.hpp"
#include "process.hpp"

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

// Parser hardening (issue 15, found by fuzzing `hil-soak report`).

// "[" and 30 000 characters without "]": std::regex recursed once per character and overflowed
// an 8 MB stack at -O2. The hand-written parser is linear and says "not a monitor line".
TEST(SoakRecord, AnUnclosedBracketOf30000CharactersIsNotAMonitorLine) {
  std::string rig = "unchanged";
  MonitorSecond s;
  EXPECT_FALSE(parse_monitor_line("[" + std::string(30000, 'x'), rig, s));
  EXPECT_FALSE(parse_monitor_line("[" + std::string(30000, '1'), rig, s));
  EXPECT_FALSE(parse_monitor_line("[soak] " + std::string(30000, '1'), rig, s));
  EXPECT_EQ(rig, "unchanged");
  EXPECT_FALSE(parse_log_time_s("[" + std::string(30000, '1')).has_value());
  EXPECT_FALSE(parse_exit_line("rig exit", "rig").has_value());
  // A monitor line with a 30 000-digit rig name and values is still parsed.
  ASSERT_TRUE(parse_monitor_line(
      "[" + std::string(30000, 'r') + "] 1.0 Hz seq 1 gaps 0 (0 missing) wake max - overruns 2",
      rig, s));
  EXPECT_EQ(rig.size(), 30000u);
  EXPECT_DOUBLE_EQ(s.overruns_total, 2);
}

// Found by fuzz_monitor_log_line: " gaps N" at the very end of the line made the check for
// " (M missing)" call substr past the end (std::out_of_range, not a named error).
TEST(SoakRecord, GapsAtTheEndOfTheLineIsANamedFieldError) {
  std::string rig;
  MonitorSecond s;
  for (const char* line : {"[soak] 100 Hz seq 546 gaps 0",
                           "[soak] 1004.0 Hz seq 773 oa[soak] 1403.0 Hz seq 773 gaps 0"}) {
    try {
      parse_monitor_line(line, rig, s);
      ADD_FAILURE() << "accepted: " << line;
    } catch (const SoakFieldError& e) {
      EXPECT_EQ(e.field(), "missing") << line;
    }
  }
}

namespace {

std::string field_error(const std::string& line) {
  std::string rig;
  MonitorSecond s;
  try {
    parse_monitor_line(line, rig, s);
  } catch (const SoakFieldError& e) {
    return e.field();
  }
  return "";
}

}  // namespace

// What escaped as "stod" (std::invalid_argument / std::out_of_range without file or line): each
// malformed value of a monitor line is a SoakFieldError naming the field.
TEST(SoakRecord, AMalformedMonitorValueNamesTheField) {
  EXPECT_EQ(field_error("[soak] . Hz seq 1 gaps 0 (0 missing)"), "rate (Hz)");
  EXPECT_EQ(field_error("[soak] 1.0 Hz seq 1 gaps 0 (0 missing) wake max . us"), "wake max");
  EXPECT_EQ(field_error("[soak] 1.0 Hz seq 1 gaps " + std::string(400, '9') + " (0 missing)"),
            "gaps");
  EXPECT_EQ(field_error("[soak] 1.0 Hz seq 1 gaps 0 (x missing)"), "missing");
  EXPECT_EQ(field_error("[soak] 1.0 Hz seq 1 gaps 0 (0 missing) overruns 1e999"), "overruns");
  EXPECT_EQ(field_error("[soak] 1.0 Hz seq 1 frames s/r/bad 1/2"), "frames s/r/bad");
  EXPECT_EQ(field_error("[soak] 1.0 Hz seq 1 frames s/r/bad 1/x/3"), "frames received");
  EXPECT_EQ(field_error("[soak] 1.0 Hz seq 1 dut lat nan us alive"), "dut lat");
  // Not monitor lines at all (no "N Hz seq" head): not an error.
  EXPECT_EQ(field_error("[2026-12-13 14:38:31.188] [info] link load 30 %"), "");
  EXPECT_EQ(field_error("[soak] fast Hz"), "");
}

// What escaped as "stoi": an exit status beyond int.
TEST(SoakRecord, AnExitStatusBeyondIntNamesTheField) {
  EXPECT_EQ(parse_exit_line("rig exit 2", "rig"), 2);
  EXPECT_EQ(parse_exit_line("monitor exit -1", "monitor"), -1);
  EXPECT_FALSE(parse_exit_line("rig exit 2", "monitor").has_value());
  try {
    parse_exit_line("rig exit 99999999999", "rig");
    FAIL() << "no error";
  } catch (const SoakFieldError& e) {
    EXPECT_EQ(e.field(), "rig exit status");
    EXPECT_NE(std::string(e.what()).find("99999999999"), std::string::npos) << e.what();
  }
}

// `tm_year -= 1900` overflowed for the year -2147483648 (and a year beyond int was undefined in
// sscanf): the year is range-checked before any arithmetic.
TEST(SoakRecord, AnAbsurdLogYearIsANamedError) {
  const auto t = parse_log_time_s("[2026-12-13 14:38:31.188] [info] link load 30 %");
  ASSERT_TRUE(t.has_value());
  EXPECT_DOUBLE_EQ(*t, 1797172711.188);
  for (const char* year : {"-2147483648", "2147483647", "99999999999999999999", "1969", "10000"}) {
    try {
      parse_log_time_s(std::string("[") + year + "-01-01 00:00:00.000] [info] x");
      ADD_FAILURE() << year << ": no error";
    } catch (const SoakFieldError& e) {
      EXPECT_EQ(e.field(), "log timestamp year") << year;
    }
  }
  EXPECT_THROW(parse_log_time_s("[2026-13-01 00:00:00.000] x"), SoakFieldError);
  EXPECT_THROW(parse_log_time_s("[2026-12-01 24:00:00.000] x"), SoakFieldError);
  EXPECT_THROW(parse_log_time_s("[2026-12-01 00:00:61.5] x"), SoakFieldError);
  EXPECT_FALSE(parse_log_time_s("[1/3] Building CXX object").has_value());
  EXPECT_FALSE(parse_log_time_s("rig 'soak': 3 samples").has_value());
}

namespace {

// A copy of the recorded partial run with `file` replaced by / appended with `text`.
std::string record_with(const std::string& file, const std::string& text, bool append) {
  namespace fs = std::filesystem;
  const std::string dir = hil::test::make_temp_dir() + "/run";
  fs::copy(std::string(HIL_SOAK_TEST_DATA) + "/recorded-partial", dir, fs::copy_options::recursive);
  std::ofstream(dir + "/" + file, append ? std::ios::app : std::ios::trunc) << text;
  return dir;
}

std::string load_error(const std::string& dir, double until_s = -1) {
  try {
    load_soak_record(dir, "", until_s);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Through load_soak_record: the errors name the file and the line (and the field).
TEST(SoakRecord, RecordErrorsNameFileLineAndField) {
  // The 30 000-character line: read, not a crash, not an error.
  EXPECT_EQ(load_error(record_with("monitor.txt", "[" + std::string(30000, 'x') + "\n", true)), "");
  // monitor.txt has 30 lines: the appended one is line 31.
  const std::string e1 =
      load_error(record_with("monitor.txt", "[soak] . Hz seq 1 gaps 0 (0 missing)\n", true));
  EXPECT_NE(e1.find("monitor.txt:31: rate (Hz): not a number: '.'"), std::string::npos) << e1;
  const std::string e2 = load_error(record_with("rig.txt", "rig exit 99999999999\n", true));
  EXPECT_NE(e2.find("rig.txt:41: rig exit status"), std::string::npos) << e2;
  const std::string e3 =
      load_error(record_with("rig.txt", "[-2147483648-01-01 00:00:00.000] [info] x\n", false), 10);
  EXPECT_NE(e3.find("rig.txt:1: log timestamp year"), std::string::npos) << e3;
  const std::string e4 = load_error(
      record_with("resources.csv", "t_s,rig_rss_kib,rig_fds\n0,128000,11\n5,12abc,11\n", false));
  EXPECT_NE(e4.find("resources.csv:3: column rig_rss_kib: not a number: '12abc'"),
            std::string::npos)
      << e4;
}
