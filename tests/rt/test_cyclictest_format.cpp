// Histograms in cyclictest's text format: our writer against cyclictest's layout, our reader
// against a file cyclictest itself wrote.
#include "hil/rt/cyclictest_format.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace hil::rt {
namespace {

TEST(CyclictestFormat, WritesCyclictestsLayoutExactly) {
  LatencyHistogram a;
  for (int64_t ns : {1'200, 1'900, 3'100, 9'000}) a.record(ns);  // 9 us overflows 4 bins
  LatencyHistogram b;
  b.record(400);
  const std::array<uint64_t, 1> cycles = {3};
  const std::array columns = {histogram_column(a, cycles, 1, 4), histogram_column(b, {}, 0, 4)};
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
  LatencyHistogram h;
  for (int i = 0; i < 5; ++i) h.record(50'000);
  const std::array<uint64_t, 2> cycles = {7, 9};
  const std::array columns = {histogram_column(h, cycles, 5, 2)};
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

  LatencyHistogram h;
  add_parsed_histogram(t0, h);
  EXPECT_EQ(h.count(), 3000u);
  EXPECT_EQ(h.overflow(), 2035u);
  EXPECT_EQ(h.max_ns(), 1'892'000);
  EXPECT_EQ(h.min_ns(), 15'000);
}

TEST(CyclictestFormat, WhatWeWriteReadsBackPerColumn) {
  LatencyHistogram a, b;
  for (int i = 0; i < 1000; ++i) {
    a.record((i * 37) % 250'000);
    b.record(10'000 + (i * 11) % 400'000);  // some overflow (>= 300 us)
  }
  const std::array columns = {histogram_column(a, {}, 0, 300), histogram_column(b, {}, 0, 300)};
  std::stringstream text;
  write_cyclictest_histogram(text, columns);
  for (std::size_t col = 0; col < 2; ++col) {
    const auto& src = col == 0 ? a : b;
    text.clear();
    text.seekg(0);
    const ParsedHistogram p = read_cyclictest_histogram(text, "roundtrip", col);
    ASSERT_EQ(p.bins.size(), 300u);
    for (std::size_t i = 0; i < 300; ++i) EXPECT_EQ(p.bins[i], columns[col].bins[i]) << i;
    EXPECT_EQ(p.overflow, columns[col].overflow);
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

// Below 128 us every bucket lies inside one 1 us bin: the file is exactly what a 1 us histogram
// of the raw values would hold (the oracle here counts the raw values itself).
TEST(CyclictestFormat, FileBinsAreExactBelow128Microseconds) {
  LatencyHistogram h;
  std::vector<uint64_t> expected(200, 0);
  uint64_t expected_overflow = 0;
  uint64_t state = 12345;
  for (int i = 0; i < 200'000; ++i) {
    state = state * 6364136223846793005u + 1442695040888963407u;
    const auto ns = static_cast<int64_t>((state >> 33) % 128'000);
    h.record(ns);
    ++expected[static_cast<std::size_t>(ns / 1000)];
  }
  for (int64_t ns : {200'000, 5'000'000}) {
    h.record(ns);
    ++expected_overflow;
  }
  const HistogramColumn c = histogram_column(h, {}, 0, 200);
  ASSERT_EQ(c.bins.size(), 200u);
  for (std::size_t us = 0; us < 200; ++us) EXPECT_EQ(c.bins[us], expected[us]) << us;
  EXPECT_EQ(c.overflow, expected_overflow);
}

// Above 128 us a bucket spans several 1 us bins; its count is written at its last one: never
// below the true value, at most 1/128 above.
TEST(CyclictestFormat, WideBucketsAreWrittenAtTheirUpperMicrosecond) {
  for (int64_t ns : {128'000, 300'500, 1'234'567, 9'876'543}) {
    LatencyHistogram h;
    h.record(ns);
    const HistogramColumn c = histogram_column(h);
    std::size_t at = c.bins.size();
    for (std::size_t us = 0; us < c.bins.size(); ++us) {
      if (c.bins[us] != 0) at = us;
    }
    ASSERT_LT(at, c.bins.size()) << ns;
    EXPECT_GE(static_cast<int64_t>(at), ns / 1000) << ns;
    EXPECT_LE(static_cast<int64_t>(at) * 1000, ns + ns / 128) << ns;
  }
}

// Fuzzing findings, each with its regression.
TEST(CyclictestFormat, NegativeOverflowCountIsRejectedNotReadAs2To64) {
  std::istringstream in("# Histogram\n000000 000001\n# Histogram Overflows: -1\n");
  try {
    read_cyclictest_histogram(in, "neg.hist");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("neg.hist:3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Histogram Overflows"), std::string::npos) << e.what();
  }
  std::istringstream negative_count("# Histogram\n000000 -5\n");
  EXPECT_THROW(read_cyclictest_histogram(negative_count, "neg.hist"), std::runtime_error);
  std::istringstream too_big("# Histogram\n000000 18446744073709551616\n");
  EXPECT_THROW(read_cyclictest_histogram(too_big, "big.hist"), std::runtime_error);
}

TEST(CyclictestFormat, SaturatedCountsWriteAndReadBack) {
  constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
  LatencyHistogram h;
  h.add_bin_count(1, kMax);
  h.add_overflow(kMax, 4'000);
  const std::array columns = {histogram_column(h, {}, 0, 4)};
  std::stringstream text;
  write_cyclictest_histogram(text, columns);
  EXPECT_NE(text.str().find("# Histogram Overflows: 18446744073709551615\n"), std::string::npos)
      << text.str();
  const ParsedHistogram p = read_cyclictest_histogram(text, "sat.hist");
  EXPECT_EQ(p.overflow, kMax);
  EXPECT_EQ(p.bins.at(1), kMax);
  LatencyHistogram back;
  add_parsed_histogram(p, back);
  EXPECT_EQ(back.count(), kMax);
}

TEST(CyclictestFormat, HugeMinAndMaxAreRejectedOrSaturatedWithoutOverflow) {
  std::istringstream in("# Histogram\n000000 000001\n# Min Latencies: 99999999999999999\n");
  try {
    read_cyclictest_histogram(in, "minmax.hist");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("minmax.hist:3: Min Latencies"), std::string::npos)
        << e.what();
  }
  ParsedHistogram p;  // built by hand: add_parsed_histogram saturates (min_us * 1000 was UB)
  p.bins = {1};
  p.min_us = std::numeric_limits<int64_t>::max();
  p.max_us = std::numeric_limits<int64_t>::max();
  LatencyHistogram h;
  add_parsed_histogram(p, h);
  EXPECT_EQ(h.max_ns(), std::numeric_limits<int64_t>::max() / 1000 * 1000);
}

TEST(CyclictestFormat, AShortLineWithAHugeBinIsRejectedBeforeAllocating) {
  std::istringstream in("9999999 1\n");
  try {
    read_cyclictest_histogram(in, "short.hist");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    // Issue 15: past the documented maximum (kCyclictestMaxBins) before any order check.
    EXPECT_NE(std::string(e.what()).find("short.hist:1: bin 9999999 beyond the largest bin the "
                                         "reader accepts (999999 us)"),
              std::string::npos)
        << e.what();
  }
  std::istringstream late("42 1\n");
  try {
    read_cyclictest_histogram(late, "late.hist");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("late.hist:1: bin 42 out of order: expected bin 0"),
              std::string::npos)
        << e.what();
  }
  std::istringstream gap("# Histogram\n000000 000001\n000002 000001\n");
  EXPECT_THROW(read_cyclictest_histogram(gap, "gap.hist"), std::runtime_error);
}

TEST(CyclictestFormat, BinsBeyondTheDocumentedMaximumAreRejectedNamingTheLine) {
  // In order and without gaps, but one bin past kCyclictestMaxBins: the reader stops there
  // instead of growing with a file of any length.
  std::string text = "# Histogram\n";
  text.reserve(kCyclictestMaxBins * 9 + 64);
  for (std::size_t i = 0; i <= kCyclictestMaxBins; ++i) text += std::to_string(i) + " 0\n";
  std::istringstream in(text);
  try {
    read_cyclictest_histogram(in, "long.hist");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("long.hist:" + std::to_string(kCyclictestMaxBins + 2) +
                                         ": bin " + std::to_string(kCyclictestMaxBins) +
                                         " beyond the largest bin"),
              std::string::npos)
        << e.what();
  }
  // The last bin allowed still reads.
  text.resize(text.rfind(std::to_string(kCyclictestMaxBins) + " 0\n"));
  std::istringstream ok(text);
  EXPECT_EQ(read_cyclictest_histogram(ok, "max.hist").bins.size(), kCyclictestMaxBins);
}

}  // namespace
}  // namespace hil::rt
