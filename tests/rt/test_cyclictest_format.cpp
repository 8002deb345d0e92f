// Histograms in cyclictest's text format: our writer against cyclictest's layout, our reader
// against a file cyclictest itself wrote.
#include "hil/rt/cyclictest_format.hpp"

#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace hil::rt {
namespace {

TEST(CyclictestFormat, WritesCyclictestsLayoutExactly) {
  LatencyHistogram<4> a;
  for (int64_t ns : {1'200, 1'900, 3'100, 9'000}) a.record(ns);  // 9 us overflows
  LatencyHistogram<4> b;
  b.record(400);
  const std::array<uint64_t, 1> cycles = {3};
  const std::array columns = {histogram_column(a, cycles, 1), histogram_column(b)};
  std::ostringstream out;
  write_cyclictest_histogram(out, columns);
  EXPECT_EQ(out.str(),
            "# Histogram\n"
            "000000 000000\t000001\n"
            "000001 000002\t000000\n"
            "000002 000000\t000000\n"
            "000003 000001\t000000\n"
            "# Total: 000000003 000000001\n"
            "# Min Latencies: 00001 00000\n"
            "# Avg Latencies: 00003 00000\n"
            "# Max Latencies: 00009 00000\n"
            "# Histogram Overflows: 00001 00000\n"
            "# Histogram Overflow at cycle number:\n"
            "# Thread 0: 00003\n"
            "# Thread 1:\n");
}

TEST(CyclictestFormat, MoreOverflowsThanRecordedCyclesAreCountedAsOthers) {
  LatencyHistogram<2> h;
  for (int i = 0; i < 5; ++i) h.record(50'000);
  const std::array<uint64_t, 2> cycles = {7, 9};
  const std::array columns = {histogram_column(h, cycles, 5)};
  std::ostringstream out;
  write_cyclictest_histogram(out, columns);
  EXPECT_NE(out.str().find("# Thread 0: 00007 00009 # 00003 others\n"), std::string::npos)
      << out.str();
}

TEST(CyclictestFormat, ReadsAFileCyclictestWrote) {
  // `cyclictest -m -q -l 3000 -i 200 -h 40 -p 50 -t 2` on the development VM (under load).
  std::ifstream in(std::string(HIL_TEST_DATA_DIR) + "/cyclictest-2threads.hist");
  ASSERT_TRUE(in);
  const ParsedHistogram t0 = read_cyclictest_histogram(in, "cyclictest-2threads.hist", 0);
  EXPECT_EQ(t0.bins.size(), 40u);
  EXPECT_EQ(std::accumulate(t0.bins.begin(), t0.bins.end(), uint64_t{0}), 965u);
  EXPECT_EQ(t0.overflow, 2035u);
  EXPECT_EQ(t0.min_us, 15);
  EXPECT_EQ(t0.max_us, 1892);
  in.clear();
  in.seekg(0);
  const ParsedHistogram t1 = read_cyclictest_histogram(in, "cyclictest-2threads.hist", 1);
  EXPECT_EQ(std::accumulate(t1.bins.begin(), t1.bins.end(), uint64_t{0}), 25u);
  EXPECT_EQ(t1.overflow, 2651u);
  EXPECT_EQ(t1.max_us, 1093);

  LatencyHistogram<10000> h;
  add_parsed_histogram(t0, h);
  EXPECT_EQ(h.count(), 3000u);
  EXPECT_EQ(h.overflow(), 2035u);
  EXPECT_EQ(h.max_ns(), 1'892'000);
  EXPECT_EQ(h.min_ns(), 15'000);
}

TEST(CyclictestFormat, WhatWeWriteReadsBackPerColumn) {
  LatencyHistogram<300> a, b;
  for (int i = 0; i < 1000; ++i) {
    a.record((i * 37) % 250'000);
    b.record(10'000 + (i * 11) % 400'000);  // some overflow (>= 300 us)
  }
  const std::array columns = {histogram_column(a), histogram_column(b)};
  std::stringstream text;
  write_cyclictest_histogram(text, columns);
  for (std::size_t col = 0; col < 2; ++col) {
    const auto& src = col == 0 ? a : b;
    text.clear();
    text.seekg(0);
    const ParsedHistogram p = read_cyclictest_histogram(text, "roundtrip", col);
    ASSERT_EQ(p.bins.size(), src.bin_count());
    for (std::size_t i = 0; i < src.bin_count(); ++i) EXPECT_EQ(p.bins[i], src.bin(i)) << i;
    EXPECT_EQ(p.overflow, src.overflow());
    EXPECT_EQ(p.max_us, src.max_ns() / 1000);
    EXPECT_EQ(p.min_us, src.min_ns() / 1000);
  }
}

TEST(CyclictestFormat, MalformedInputNamesTheSourceAndLine) {
  std::istringstream bad("# Histogram\n000000 000001\nhello world\n");
  try {
    read_cyclictest_histogram(bad, "run.hist");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run.hist:3:"), std::string::npos) << e.what();
  }
  std::istringstream missing_column("# Histogram\n000000 000001\n");
  EXPECT_THROW(read_cyclictest_histogram(missing_column, "one-thread.hist", 1), std::runtime_error);
  std::istringstream not_a_histogram("# just a comment\n");
  EXPECT_THROW(read_cyclictest_histogram(not_a_histogram, "empty.hist"), std::runtime_error);
}

}  // namespace
}  // namespace hil::rt
