#include "hil/rig/histogram_json.hpp"

#include <algorithm>
#include <vector>

namespace hil::rig {
namespace {

using rt::LatencyHistogram;

struct Group {
  std::size_t first = 0, last = 0;  // histogram bucket indices, inclusive
  uint64_t n = 0;
};

// Non-empty groups of `width` buckets aligned to multiples of width. Widths up to 128 divide the
// exact region (256 buckets) and every octave (128 buckets, starting at 256 + k * 128), so a group
// never spans two octaves.
std::vector<Group> groups_of(const LatencyHistogram& h, std::size_t width) {
  std::vector<Group> out;
  for (std::size_t b = 0; b < LatencyHistogram::kBucketCount; ++b) {
    const uint64_t n = h.bucket(b);
    if (n == 0) continue;
    const std::size_t first = b / width * width;
    if (out.empty() || out.back().first != first) {
      const std::size_t last = std::min(first + width, LatencyHistogram::kBucketCount) - 1;
      out.push_back({first, last, 0});
    }
    out.back().n += n;
  }
  return out;
}

double us_of(int64_t ns) {
  return static_cast<double>(ns) / 1e3;
}

}  // namespace

nlohmann::json histogram_buckets_json(const LatencyHistogram& h, std::size_t max_buckets) {
  std::vector<Group> groups;
  // One octave per group at the widest (at most ~64 octaves): always few enough, so the loop ends.
  for (std::size_t width = 1;; width *= 2) {
    groups = groups_of(h, width);
    if (groups.size() <= std::max<std::size_t>(max_buckets, 1) ||
        width >= LatencyHistogram::kSubBuckets) {
      break;
    }
  }
  nlohmann::json buckets = nlohmann::json::array();
  for (const auto& g : groups) {
    // The group's bounds, not only its non-empty buckets': merged bars stay evenly wide.
    buckets.push_back({{"lo_us", us_of(LatencyHistogram::bucket_lower_ns(g.first))},
                       {"hi_us", us_of(LatencyHistogram::bucket_upper_ns(g.last))},
                       {"n", g.n}});
  }
  return {{"count", h.count()},
          {"unit", "us"},
          {"overflow", h.overflow()},
          {"buckets", std::move(buckets)}};
}

}  // namespace hil::rig
