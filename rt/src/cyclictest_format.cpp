#include "hil/rt/cyclictest_format.hpp"

#include <cinttypes>
#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace hil::rt {
namespace {

// cyclictest prints whole microseconds, truncated.
long long whole_us(double ns) {
  return static_cast<long long>(ns / 1000.0);
}

std::string zero_padded(uint64_t v, int width) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%0*" PRIu64, width, v);
  return buf;
}

std::string zero_padded_signed(long long v, int width) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%0*lld", width, v);
  return buf;
}

}  // namespace

void write_cyclictest_histogram(std::ostream& out, std::span<const HistogramColumn> columns) {
  std::size_t bins = 0;
  for (const auto& c : columns) bins = std::max(bins, c.bins.size());
  out << "# Histogram\n";
  for (std::size_t i = 0; i < bins; ++i) {
    out << zero_padded(i, 6) << ' ';
    for (std::size_t j = 0; j < columns.size(); ++j) {
      if (j > 0) out << '\t';
      out << zero_padded(i < columns[j].bins.size() ? columns[j].bins[i] : 0, 6);
    }
    out << '\n';
  }
  auto row = [&](const char* title, auto value_of, int width) {
    out << "# " << title << ':';
    for (const auto& c : columns) out << ' ' << value_of(c, width);
    out << '\n';
  };
  row(
      "Total",
      [](const HistogramColumn& c, int w) {
        uint64_t total = 0;
        for (const uint64_t n : c.bins) total += n;
        return zero_padded(total, w);
      },
      9);
  row(
      "Min Latencies",
      [](const HistogramColumn& c, int w) { return zero_padded_signed(whole_us(c.min_ns), w); }, 5);
  row(
      "Avg Latencies",
      [](const HistogramColumn& c, int w) { return zero_padded_signed(whole_us(c.mean_ns), w); },
      5);
  row(
      "Max Latencies",
      [](const HistogramColumn& c, int w) { return zero_padded_signed(whole_us(c.max_ns), w); }, 5);
  row(
      "Histogram Overflows",
      [](const HistogramColumn& c, int w) { return zero_padded(c.overflow, w); }, 5);
  out << "# Histogram Overflow at cycle number:\n";
  for (std::size_t j = 0; j < columns.size(); ++j) {
    const auto& c = columns[j];
    out << "# Thread " << j << ':';
    const std::size_t shown = std::min<std::size_t>(
        c.overflow_cycles.size(), static_cast<std::size_t>(c.overflow_cycles_total));
    for (std::size_t k = 0; k < shown; ++k) out << ' ' << zero_padded(c.overflow_cycles[k], 5);
    if (c.overflow_cycles_total > shown) {
      out << " # " << zero_padded(c.overflow_cycles_total - shown, 5) << " others";
    }
    out << '\n';
  }
}

ParsedHistogram read_cyclictest_histogram(std::istream& in, const std::string& source,
                                          std::size_t column) {
  ParsedHistogram parsed;
  std::string line;
  int line_number = 0;
  bool seen_header = false;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(source + ":" + std::to_string(line_number) + ": " + what);
  };
  // "# Title: v0 v1 ..." -> value of the wanted column.
  auto summary_value = [&](const std::string& rest) -> long long {
    std::istringstream ls(rest);
    long long v = 0;
    for (std::size_t j = 0; j <= column; ++j) {
      if (!(ls >> v)) fail("expected a value for column " + std::to_string(column));
    }
    return v;
  };
  auto starts_with = [&](const char* prefix) { return line.rfind(prefix, 0) == 0; };
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (starts_with("# Histogram Overflows:")) {
        parsed.overflow = static_cast<uint64_t>(summary_value(line.substr(22)));
      } else if (starts_with("# Histogram Overflow at")) {
        // cycle numbers: not needed to rebuild the distribution
      } else if (starts_with("# Histogram")) {
        seen_header = true;
      } else if (starts_with("# Min Latencies:")) {
        parsed.min_us = summary_value(line.substr(16));
      } else if (starts_with("# Max Latencies:")) {
        parsed.max_us = summary_value(line.substr(16));
      }
      continue;
    }
    std::istringstream ls(line);
    long long bin = -1;
    if (!(ls >> bin) || bin < 0 || bin > 10'000'000) {
      fail("expected '<bin in us> <count> ...', got '" + line + "'");
    }
    long long count = 0;
    for (std::size_t j = 0; j <= column; ++j) {
      if (!(ls >> count) || count < 0) {
        fail("bin " + std::to_string(bin) + " has no count for column " + std::to_string(column));
      }
    }
    const auto index = static_cast<std::size_t>(bin);
    if (parsed.bins.size() <= index) parsed.bins.resize(index + 1, 0);
    parsed.bins[index] += static_cast<uint64_t>(count);
  }
  if (!seen_header && parsed.bins.empty())
    fail("no '# Histogram' section: not a cyclictest histogram");
  return parsed;
}

}  // namespace hil::rt
