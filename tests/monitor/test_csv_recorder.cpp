// CsvRecorder: header, one row per sample, gaps per rig, rotation at the size limit.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "hil/link/ports.hpp"
#include "hil/monitor/csv_recorder.hpp"
#include "hil/monitor/port_table.hpp"

namespace {

using hil::monitor::CsvRecorder;
using hil::monitor::PortTableSample;
using hil::monitor::ReceivedTelemetry;

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

ReceivedTelemetry sample(const char* rig, uint64_t seq) {
  ReceivedTelemetry r;
  std::snprintf(r.rig_name.data(), r.rig_name.size(), "%s", rig);
  r.sample.seq = seq;
  r.sample.rig_time_ns = static_cast<int64_t>(seq) * 1'000'000;
  r.receive_time_ns = r.sample.rig_time_ns + 30'000;
  r.sample.state_count = 2;
  r.sample.state[0] = 0.5;
  r.sample.state[1] = -0.25;
  r.sample.sensor_count = 1;
  r.sample.sensor_counts[0] = -7;
  r.sample.actuator_count = 1;
  r.sample.duty[0] = 0.125;
  r.sample.dut_alive = true;
  return r;
}

// Two states, one encoder, one duty: the shape of sample().
PortTableSample table(const char* rig, const char* sensor = "pendulum_angle") {
  using hil::link::PortKind;
  const std::array<hil::link::PortDescriptor, 1> sensors = {
      {{sensor, PortKind::kQuadratureCounts, 32, "rad", 0.0015, 0, 1, ""}}};
  const std::array<hil::link::PortDescriptor, 1> actuators = {
      {{"motor_duty", PortKind::kPwmDuty, 16, "1", 1.0 / 32767, 0, 1, ""}}};
  const std::array<std::string_view, 2> states = {"theta_rad", "theta_dot_rad_s"};
  PortTableSample t = hil::monitor::make_port_table("rwp", 0xabc, states, sensors, actuators);
  hil::monitor::set_fixed(t.rig_name, rig);
  return t;
}

// The cell of `row` under column `name` of `header`.
std::string cell(const std::string& header, const std::string& row, const std::string& name) {
  const auto head = split(header);
  const auto cells = split(row);
  for (std::size_t i = 0; i < head.size() && i < cells.size(); ++i) {
    if (head[i] == name) return cells[i];
  }
  return "<no column>";
}

class CsvRecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("csv-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(CsvRecorderTest, HeaderAndRowsWithColumnsInHeaderOrder) {
  const std::string path = (dir_ / "t.csv").string();
  {
    CsvRecorder rec(path, 1 << 20);
    rec.record(sample("rigA", 0));
    rec.record(sample("rigA", 1));
    rec.close();
    EXPECT_EQ(rec.rows(), 2u);
    EXPECT_EQ(rec.gap_events(), 0u);
  }
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], CsvRecorder::header());
  const auto head = split(lines[0]);
  const auto row = split(lines[2]);
  ASSERT_EQ(row.size(), head.size()) << lines[2];
  const auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < head.size(); ++i) {
      if (head[i] == name) return row[i];
    }
    return std::string("<no column>");
  };
  EXPECT_EQ(col("rig"), "rigA");
  EXPECT_EQ(col("seq"), "1");
  EXPECT_EQ(col("gap_before"), "0");
  EXPECT_EQ(col("rig_time_ns"), "1000000");
  EXPECT_EQ(col("receive_time_ns"), "1030000");
  EXPECT_EQ(col("x0"), "0.5");
  EXPECT_EQ(col("x1"), "-0.25");
  EXPECT_EQ(col("x2"), "");  // beyond state_count
  EXPECT_EQ(col("sensor0"), "-7");
  EXPECT_EQ(col("duty0"), "0.125");
  EXPECT_EQ(col("dut_alive"), "1");
  EXPECT_EQ(col("end_of_run"), "0");
}

// What a SIGKILL leaves (issue 15): the file on disk holds whole rows only, and after flush() (once
// a second in hil-monitor) every row so far. stdio's 1 MiB buffer used to write a row split at
// its boundary, and nothing reached the disk until the buffer filled.
TEST_F(CsvRecorderTest, TheFileOnDiskHoldsOnlyWholeRowsAndFlushWritesThemAll) {
  const std::string path = (dir_ / "t.csv").string();
  CsvRecorder rec(path, uint64_t{1} << 30);
  const std::size_t header_cells = split(CsvRecorder::header()).size();
  const auto check_whole_rows = [&](const char* when) {
    SCOPED_TRACE(when);
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.empty()) return std::size_t{0};
    EXPECT_EQ(text.back(), '\n') << "the file ends in half a row";
    std::size_t rows = 0;
    for (const auto& line : lines_of(path)) {
      EXPECT_EQ(split(line).size(), header_cells) << line;
      ++rows;
    }
    return rows - 1;  // the header
  };
  uint64_t seq = 0;
  for (int chunk = 0; chunk < 20; ++chunk) {
    for (int i = 0; i < 997; ++i) rec.record(sample("rigA", seq++));
    check_whole_rows("while recording");
  }
  EXPECT_GT(check_whole_rows("before flush"), 0u) << "nothing reached the disk before a flush";
  rec.flush();
  EXPECT_EQ(check_whole_rows("after flush"), seq);
  rec.close();
}

TEST_F(CsvRecorderTest, PositionalHeaderHasEveryChannel) {
  const auto head = split(CsvRecorder::header());
  EXPECT_EQ(std::count(head.begin(), head.end(), "sensor11"), 1);
  EXPECT_EQ(std::count(head.begin(), head.end(), "duty11"), 1);
  EXPECT_EQ(std::count(head.begin(), head.end(), "x7"), 1);
  EXPECT_EQ(head.size(), 6u + 8u + 12u + 12u + 11u);
}

// One rig (--rig) whose table is known before its first sample: the columns carry the ports'
// names and the unit of the recorded value, in every rotated part; the table follows as a comment.
TEST_F(CsvRecorderTest, OneRigWithItsPortTableGetsNamedColumns) {
  const std::string path = (dir_ / "n.csv").string();
  CsvRecorder rec(path, 4096, "main");
  rec.set_ports(table("other", "foreign_angle"));  // another rig's table names nothing here
  rec.set_ports(table("main"));
  for (uint64_t i = 0; i < 60; ++i) rec.record(sample("main", i));
  rec.close();
  EXPECT_TRUE(rec.named_columns());
  ASSERT_GE(rec.files().size(), 2u);
  const std::string expect_header =
      "rig,seq,gap_before,rig_time_ns,receive_time_ns,sim_time_s,theta_rad,theta_dot_rad_s,"
      "pendulum_angle[count],motor_duty[1],wakeup_latency_max_ns,wakeup_latency_last_ns,"
      "exec_time_max_ns,overruns_total,cycles_total,frames_sent,frames_received,frames_bad,"
      "dut_latency_last_ns,dut_alive,end_of_run";
  EXPECT_EQ(CsvRecorder::header(table("main")), expect_header);
  uint64_t rows = 0;
  for (const auto& f : rec.files()) {
    const auto lines = lines_of(f);
    ASSERT_GE(lines.size(), 4u) << f;
    EXPECT_EQ(lines[0], expect_header) << f;
    EXPECT_EQ(lines[1], CsvRecorder::comment(table("main"))) << f;
    EXPECT_EQ(lines[2], CsvRecorder::comment(table("other", "foreign_angle"))) << f;
    for (std::size_t i = 3; i < lines.size(); ++i) {
      ASSERT_EQ(split(lines[i]).size(), split(expect_header).size()) << lines[i];
      EXPECT_EQ(cell(lines[0], lines[i], "theta_dot_rad_s"), "-0.25");
      EXPECT_EQ(cell(lines[0], lines[i], "pendulum_angle[count]"), "-7");
      EXPECT_EQ(cell(lines[0], lines[i], "motor_duty[1]"), "0.125");
      EXPECT_EQ(cell(lines[0], lines[i], "dut_alive"), "1");
      ++rows;
    }
  }
  EXPECT_EQ(rows, 60u);
  EXPECT_EQ(lines_of(path)[1].rfind("# ports rig=main plant=rwp hash=0x00000abc ", 0), 0u);
}

// The table arrives after the first sample: the columns stay positional for the whole recording
// and the table is written as a comment where it arrived (and after the header of later parts).
TEST_F(CsvRecorderTest, TableAfterTheFirstSampleFallsBackToPositionalWithAComment) {
  const std::string path = (dir_ / "late.csv").string();
  CsvRecorder rec(path, 1 << 20, "main");
  rec.record(sample("main", 0));
  rec.set_ports(table("main"));
  rec.set_ports(table("main"));  // the same table again: no second comment
  rec.record(sample("main", 1));
  rec.close();
  EXPECT_FALSE(rec.named_columns());
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], CsvRecorder::header());
  EXPECT_EQ(cell(lines[0], lines[1], "sensor0"), "-7");
  EXPECT_EQ(lines[2], CsvRecorder::comment(table("main")));
  EXPECT_EQ(split(lines[2]).size(), 1u);  // one cell for a CSV reader that ignores no comment
  EXPECT_EQ(cell(lines[0], lines[3], "seq"), "1");
  EXPECT_EQ(cell(lines[0], lines[3], "duty0"), "0.125");
}

// Several rigs (no --rig): positional columns, one comment per rig's table, a changed table again.
TEST_F(CsvRecorderTest, SeveralRigsArePositionalWithOneCommentPerTable) {
  const std::string path = (dir_ / "multi.csv").string();
  CsvRecorder rec(path, 1 << 20);
  rec.set_ports(table("a"));
  rec.set_ports(table("b", "cart_position"));
  rec.record(sample("a", 0));
  rec.record(sample("b", 0));
  rec.set_ports(table("b", "wheel_angle"));  // b restarted with another table
  rec.record(sample("b", 1));
  rec.close();
  EXPECT_FALSE(rec.named_columns());
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[0], CsvRecorder::header());
  EXPECT_EQ(lines[1], CsvRecorder::comment(table("a")));
  EXPECT_EQ(lines[2], CsvRecorder::comment(table("b", "cart_position")));
  EXPECT_NE(lines[2].find("sensors=cart_position:1:rad:"), std::string::npos) << lines[2];
  EXPECT_EQ(cell(lines[0], lines[3], "rig"), "a");
  EXPECT_EQ(cell(lines[0], lines[4], "rig"), "b");
  EXPECT_EQ(lines[5], CsvRecorder::comment(table("b", "wheel_angle")));
  EXPECT_EQ(cell(lines[0], lines[6], "sensor0"), "-7");
}

TEST_F(CsvRecorderTest, EmptyRecordingStillHasItsHeader) {
  const std::string path = (dir_ / "e.csv").string();
  CsvRecorder rec(path, 1 << 20, "main");
  rec.set_ports(table("main"));
  rec.close();
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], CsvRecorder::header(table("main")));
}

TEST_F(CsvRecorderTest, GapsAreCountedPerRigAndWrittenInTheRow) {
  const std::string path = (dir_ / "g.csv").string();
  CsvRecorder rec(path, 1 << 20);
  rec.record(sample("a", 10));
  rec.record(sample("b", 0));
  rec.record(sample("a", 11));
  rec.record(sample("a", 15));  // 12, 13, 14 missing
  rec.record(sample("b", 1));
  rec.record(sample("a", 13));  // late: not a gap
  rec.close();
  EXPECT_EQ(rec.gap_events(), 1u);
  EXPECT_EQ(rec.missing(), 3u);
  EXPECT_EQ(rec.out_of_order(), 1u);
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(split(lines[4])[1], "15");
  EXPECT_EQ(split(lines[4])[2], "3");
  EXPECT_EQ(split(lines[5])[2], "0");
}

TEST_F(CsvRecorderTest, RotatesAtTheSizeLimitWithAHeaderInEveryFile) {
  const std::string path = (dir_ / "r.csv").string();
  CsvRecorder rec(path, 4096);
  for (uint64_t i = 0; i < 200; ++i) rec.record(sample("rig", i));
  rec.close();
  ASSERT_GE(rec.files().size(), 3u);
  EXPECT_EQ(rec.files()[0], path);
  EXPECT_EQ(rec.files()[1], (dir_ / "r.1.csv").string());
  EXPECT_EQ(rec.files()[2], (dir_ / "r.2.csv").string());
  uint64_t rows = 0;
  uint64_t next_seq = 0;
  for (const auto& f : rec.files()) {
    EXPECT_LE(std::filesystem::file_size(f), 4096u) << f;
    const auto lines = lines_of(f);
    ASSERT_GE(lines.size(), 2u) << f;
    EXPECT_EQ(lines[0], CsvRecorder::header()) << f;
    for (std::size_t i = 1; i < lines.size(); ++i) {
      EXPECT_EQ(split(lines[i])[1], std::to_string(next_seq)) << f;  // nothing lost or doubled
      ++next_seq;
      ++rows;
    }
  }
  EXPECT_EQ(rows, 200u);
  EXPECT_EQ(rec.rows(), 200u);
}

TEST_F(CsvRecorderTest, BadPathAndTooSmallLimitFailWithTheName) {
  try {
    CsvRecorder rec((dir_ / "no" / "such" / "dir.csv").string(), 1 << 20);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dir.csv"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CsvRecorder((dir_ / "x.csv").string(), 100), std::runtime_error);
}

TEST(CsvRecorderNames, PartNamesPutTheIndexBeforeTheExtension) {
  EXPECT_EQ(CsvRecorder::part_name("/a/run.csv", 0), "/a/run.csv");
  EXPECT_EQ(CsvRecorder::part_name("/a/run.csv", 3), "/a/run.3.csv");
  EXPECT_EQ(CsvRecorder::part_name("/a/run", 2), "/a/run.2");
}

}  // namespace
