// CsvRecorder: header, one row per sample, gaps per rig, rotation at the size limit.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hil/monitor/csv_recorder.hpp"

namespace {

using hil::monitor::CsvRecorder;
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
