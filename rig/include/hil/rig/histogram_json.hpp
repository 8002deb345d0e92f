#pragma once
// A LatencyHistogram's buckets as JSON, for plotting the distribution after the run (the report's
// "histograms" key): {"count", "unit": "us", "overflow", "buckets": [{"lo_us", "hi_us", "n"}]}.
#include <cstddef>
#include <nlohmann/json.hpp>

#include "hil/rt/latency_histogram.hpp"

namespace hil::rig {

// Only non-empty buckets, in order. When more than max_buckets are non-empty, neighbouring buckets
// are merged in aligned power-of-two groups of the histogram's own buckets (so merged buckets stay
// log-uniform: 64, 32, ... per octave) until at most max_buckets remain; counts stay exact.
// lo_us / hi_us are the smallest and largest value of the (merged) bucket. Samples merged in only
// as lower bounds (LatencyHistogram::overflow()) are in "overflow", not in a bucket:
// sum(n) + overflow == count.
nlohmann::json histogram_buckets_json(const rt::LatencyHistogram& histogram,
                                      std::size_t max_buckets = 200);

}  // namespace hil::rig
