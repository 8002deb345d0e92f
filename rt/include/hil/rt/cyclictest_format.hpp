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

// One column of the file (cyclictest: one thread), viewing a histogram with 1 µs bins.
struct HistogramColumn {
  std::span<const uint64_t> bins;
  uint64_t overflow = 0;
  int64_t min_ns = 0;
  int64_t max_ns = 0;
  double mean_ns = 0.0;
  std::span<const uint64_t> overflow_cycles;  // the first ones recorded
  uint64_t overflow_cycles_total = 0;         // how many overflows had their cycle recorded
};

template <std::size_t Bins>
HistogramColumn histogram_column(const LatencyHistogram<Bins>& h,
                                 std::span<const uint64_t> overflow_cycles = {},
                                 uint64_t overflow_cycles_total = 0) {
  return {h.bins(),    h.overflow(),    h.min_ns(),           h.max_ns(),
          h.mean_ns(), overflow_cycles, overflow_cycles_total};
}

// Writes the columns (all with the same bin count) in cyclictest's format.
void write_cyclictest_histogram(std::ostream& out, std::span<const HistogramColumn> columns);

// What a cyclictest histogram file holds for one column.
struct ParsedHistogram {
  std::vector<uint64_t> bins;  // index = µs
  uint64_t overflow = 0;
  int64_t min_us = -1;  // -1 when the file has no such line
  int64_t max_us = -1;
};

// Reads column `column` (0 = the first thread). Throws std::runtime_error naming `source`, the
// line number and what was expected when the text is not a cyclictest histogram.
ParsedHistogram read_cyclictest_histogram(std::istream& in, const std::string& source,
                                          std::size_t column = 0);

// Adds a parsed column into a histogram. The file's overflows (>= its own range) and bins beyond
// `into`'s range go to the overflow bin; the file's min and max are the true extremes.
template <std::size_t Bins>
void add_parsed_histogram(const ParsedHistogram& parsed, LatencyHistogram<Bins>& into) {
  for (std::size_t i = 0; i < parsed.bins.size(); ++i) into.add_bin_count(i, parsed.bins[i]);
  into.add_overflow(parsed.overflow, static_cast<int64_t>(parsed.bins.size()) * 1000);
  if (parsed.min_us >= 0 && parsed.max_us >= 0) {
    into.note_extremes(parsed.min_us * 1000, parsed.max_us * 1000);
  }
}

}  // namespace hil::rt
