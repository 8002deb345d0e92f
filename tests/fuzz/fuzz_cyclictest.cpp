// cyclictest histogram reader: any text. A std::runtime_error naming the source is the documented
// outcome; an accepted file is merged into a LatencyHistogram (UBSan checks the arithmetic) and
// written again, and what is written must read back to the same bins and overflow count.
#include <exception>
#include <sstream>
#include <string>
#include <typeinfo>

#include "fuzz_support.hpp"
#include "hil/rt/cyclictest_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t column = data[0] % 3;
  std::istringstream in(std::string(hil::fuzz::as_text(data + 1, size - 1)));
  hil::rt::ParsedHistogram parsed;
  try {
    parsed = hil::rt::read_cyclictest_histogram(in, "fuzz.hist", column);
  } catch (const std::runtime_error& e) {
    hil::fuzz::expect_names(e, "fuzz.hist");
    return 0;
  } catch (const std::exception& e) {
    hil::fuzz::finding(std::string("not a runtime_error: ") + typeid(e).name() + ": " + e.what());
  }
  if (parsed.bins.size() > hil::rt::kCyclictestMaxBins) hil::fuzz::finding("too many bins");
  hil::rt::LatencyHistogram h;
  hil::rt::add_parsed_histogram(parsed, h);
  (void)h.percentile_ns(0.99);
  (void)h.mean_ns();
  // The writer's output of what was read must be readable, with the same bins and overflows.
  hil::rt::HistogramColumn c;
  c.bins = parsed.bins;
  c.overflow = parsed.overflow;
  c.min_ns = parsed.min_us < 0 ? 0 : parsed.min_us * 1000;
  c.max_ns = parsed.max_us < 0 ? 0 : parsed.max_us * 1000;
  std::ostringstream out;
  hil::rt::write_cyclictest_histogram(out, std::span<const hil::rt::HistogramColumn>(&c, 1));
  std::istringstream back(out.str());
  try {
    const auto again = hil::rt::read_cyclictest_histogram(back, "rewritten");
    if (again.bins != parsed.bins || again.overflow != parsed.overflow) {
      hil::fuzz::finding("rewritten histogram reads back differently");
    }
  } catch (const std::exception& e) {
    hil::fuzz::finding(std::string("rewritten histogram rejected: ") + e.what());
  }
  return 0;
}
