#include "hil/rt/cyclictest_format.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <istream>
#include <limits>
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

uint64_t saturating_add(uint64_t a, uint64_t b) {
  uint64_t r = 0;
  return __builtin_add_overflow(a, b, &r) ? std::numeric_limits<uint64_t>::max() : r;
}

// A whole decimal number, optionally signed; nullopt-like false on anything else or on overflow
// (std::istream >> uint64_t would accept "-1" as 2^64 - 1).
bool parse_u64(const std::string& token, uint64_t& out) {
  if (token.empty() || token.size() > 20) return false;
  uint64_t v = 0;
  for (const char ch : token) {
    if (ch < '0' || ch > '9') return false;
    if (__builtin_mul_overflow(v, uint64_t{10}, &v) ||
        __builtin_add_overflow(v, static_cast<uint64_t>(ch - '0'), &v)) {
      return false;
    }
  }
  out = v;
  return true;
}

// Microseconds whose ns value fits int64 (so min_us * 1000 cannot overflow).
constexpr int64_t kMaxUs = std::numeric_limits<int64_t>::max() / 1000;

bool parse_us(const std::string& token, int64_t& out) {
  const bool negative = !token.empty() && token[0] == '-';
  uint64_t magnitude = 0;
  if (!parse_u64(negative ? token.substr(1) : token, magnitude)) return false;
  if (magnitude > static_cast<uint64_t>(kMaxUs)) return false;
  out = negative ? -static_cast<int64_t>(magnitude) : static_cast<int64_t>(magnitude);
  return true;
}

}  // namespace

HistogramColumn histogram_column(const LatencyHistogram& h,
                                 std::span<const uint64_t> overflow_cycles,
                                 uint64_t overflow_cycles_total, std::size_t bins) {
  HistogramColumn c;
  c.bins.assign(bins, 0);
  c.overflow = h.overflow();
  c.min_ns = h.min_ns();
  c.max_ns = h.max_ns();
  c.mean_ns = h.mean_ns();
  c.overflow_cycles = overflow_cycles;
  c.overflow_cycles_total = overflow_cycles_total;
  for (std::size_t b = 0; b < LatencyHistogram::kBucketCount; ++b) {
    const uint64_t n = h.bucket(b);
    if (n == 0) continue;
    const auto us =
        static_cast<uint64_t>(std::max<int64_t>(LatencyHistogram::bucket_upper_ns(b), 0) / 1000);
    uint64_t& into = us < bins ? c.bins[us] : c.overflow;
    into = saturating_add(into, n);
  }
  return c;
}

void add_parsed_histogram(const ParsedHistogram& parsed, LatencyHistogram& into) {
  for (std::size_t i = 0; i < parsed.bins.size(); ++i) into.add_bin_count(i, parsed.bins[i]);
  const auto range_us = static_cast<int64_t>(std::min<std::size_t>(parsed.bins.size(), kMaxUs));
  into.add_overflow(parsed.overflow, range_us * 1000);
  if (parsed.min_us >= 0 && parsed.max_us >= 0) {
    into.note_extremes(std::clamp(parsed.min_us, -kMaxUs, kMaxUs) * 1000,
                       std::clamp(parsed.max_us, -kMaxUs, kMaxUs) * 1000);
  }
}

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
        for (const uint64_t n : c.bins) total = saturating_add(total, n);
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
  // The token of column `column` after `skip` leading tokens.
  auto token_of = [&](std::istringstream& ls, std::size_t skip, const std::string& what) {
    std::string token;
    for (std::size_t j = 0; j <= skip + column; ++j) {
      if (!(ls >> token)) fail("expected " + what + " for column " + std::to_string(column));
    }
    return token;
  };
  auto summary_us = [&](const std::string& rest, const char* title) {
    std::istringstream ls(rest);
    int64_t v = 0;
    if (!parse_us(token_of(ls, 0, "a value"), v)) {
      fail(std::string(title) + ": expected whole microseconds within +-" + std::to_string(kMaxUs));
    }
    return v;
  };
  auto starts_with = [&](const char* prefix) { return line.rfind(prefix, 0) == 0; };
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (starts_with("# Histogram Overflows:")) {
        std::istringstream ls(line.substr(22));
        if (!parse_u64(token_of(ls, 0, "a value"), parsed.overflow)) {
          fail("Histogram Overflows: expected an unsigned count (0..2^64-1)");
        }
      } else if (starts_with("# Histogram Overflow at")) {
        // cycle numbers: not needed to rebuild the distribution
      } else if (starts_with("# Histogram")) {
        seen_header = true;
      } else if (starts_with("# Min Latencies:")) {
        parsed.min_us = summary_us(line.substr(16), "Min Latencies");
      } else if (starts_with("# Max Latencies:")) {
        parsed.max_us = summary_us(line.substr(16), "Max Latencies");
      }
      continue;
    }
    std::istringstream ls(line);
    std::string bin_token;
    uint64_t bin = 0;
    if (!(ls >> bin_token) || !parse_u64(bin_token, bin)) {
      fail("expected '<bin in us> <count> ...', got '" + line + "'");
    }
    if (bin >= kCyclictestMaxBins) {
      fail("bin " + bin_token + " beyond the largest bin the reader accepts (" +
           std::to_string(kCyclictestMaxBins - 1) + " us)");
    }
    // In order and without gaps, as cyclictest writes them: a short line cannot make us allocate.
    if (bin != parsed.bins.size()) {
      fail("bin " + bin_token + " out of order: expected bin " +
           std::to_string(parsed.bins.size()) + " (bins run from 0 without gaps)");
    }
    std::string count_token;
    for (std::size_t j = 0; j <= column; ++j) {
      if (!(ls >> count_token)) {
        fail("bin " + bin_token + " has no count for column " + std::to_string(column));
      }
    }
    uint64_t count = 0;
    if (!parse_u64(count_token, count)) {
      fail("bin " + bin_token + ": count '" + count_token +
           "' is not an unsigned count (0..2^64-1)");
    }
    parsed.bins.push_back(count);
  }
  if (!seen_header && parsed.bins.empty())
    fail("no '# Histogram' section: not a cyclictest histogram");
  return parsed;
}

}  // namespace hil::rt
