#pragma once
// Histograms in cyclictest's text format (`cyclictest -h N` / --histfile), so a rig run can be
// fed to the tools that already read cyclictest output (OSADL plots, rteval, gnuplot scripts):
//
//   # Histogram
//   000000 000000\t000012          one line per 1 µs bin: bin, then one count per column
//   ...
//   # Total: 000099988 000100000   samples inside the bins (overflows not included)
//   # Min Latencies: 00003 00002   µs, whole
//   # Avg Latencies: 00011 00009
//   # Max Latencies: 02301 00150
//   # Histogram Overflows: 00012 00000
//   # Histogram Overflow at cycle number:
//   # Thread 0: 00017 00931 # 00002 others
//   # Thread 1:
//
// Formatting happens off the RT thread; nothing here is RT-safe.
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "hil/rt/latency_histogram.hpp"

namespace hil::rt {

// The range of the files the rig writes (--histogram-file, bench-timing) and asks cyclictest for
// (-h 9999): 10000 bins of 1 µs, 0..10 ms; later samples count as overflows.
inline constexpr std::size_t kCyclictestBins = 10000;
// The most bins the reader accepts: 1 s of 1 µs bins (cyclictest -h takes at most what memory
// allows; nobody histograms a latency past a second). Beyond it a file is rejected naming the line,
// so a file's size, not a bin number in it, bounds what reading it allocates (8 MB at most).
inline constexpr std::size_t kCyclictestMaxBins = 1'000'000;

// One column of the file (cyclictest: one thread) in 1 µs bins.
struct HistogramColumn {
  std::vector<uint64_t> bins;
  uint64_t overflow = 0;
  int64_t min_ns = 0;
  int64_t max_ns = 0;
  double mean_ns = 0.0;
  std::span<const uint64_t> overflow_cycles;  // the first ones recorded
  uint64_t overflow_cycles_total = 0;         // how many overflows had their cycle recorded
};

// A histogram's column over `bins` µs. Each bucket's count goes to the 1 µs bin of its last ns:
// exact where buckets are <= 1 µs wide (below 128 µs), a bucket's upper µs above (never
// understated; docs/timing.md). Buckets past the range and merged overflows are overflows.
HistogramColumn histogram_column(const LatencyHistogram& h,
                                 std::span<const uint64_t> overflow_cycles = {},
                                 uint64_t overflow_cycles_total = 0,
                                 std::size_t bins = kCyclictestBins);

// Writes the columns in cyclictest's format (as many bin lines as the longest column).
void write_cyclictest_histogram(std::ostream& out, std::span<const HistogramColumn> columns);

// What a cyclictest histogram file holds for one column.
struct ParsedHistogram {
  std::vector<uint64_t> bins;  // index = µs
  uint64_t overflow = 0;
  int64_t min_us = -1;  // -1 when the file has no such line
  int64_t max_us = -1;
};

// Reads column `column` (0 = the first thread). Throws std::runtime_error naming `source`, the
// line number and what was expected when the text is not a cyclictest histogram: bins must come
// in order from 0 without gaps (as cyclictest writes them, so memory stays proportional to the
// input) and there are at most kCyclictestMaxBins of them, counts and overflows are unsigned 64-bit
// decimals, min/max within +-INT64_MAX ns.
ParsedHistogram read_cyclictest_histogram(std::istream& in, const std::string& source,
                                          std::size_t column = 0);

// Adds a parsed column into a histogram. The file's overflows (>= its own range) count as
// lower-bound-only samples; the file's min and max (saturated to the int64 ns range) are the
// true extremes.
void add_parsed_histogram(const ParsedHistogram& parsed, LatencyHistogram& into);

}  // namespace hil::rt
