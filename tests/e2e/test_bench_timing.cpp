// hil-rig bench-timing runs end to end (rig loop + firmware, then cyclictest) and its two outputs
// agree: the JSON tables and the cyclictest-format histogram file. No timing is asserted.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>

#include "hil/rt/cyclictest_format.hpp"
#include "process.hpp"

namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

TEST(BenchTiming, RigAndCyclictestTablesMatchTheHistogramFile) {
  const std::string dir = hil::test::make_temp_dir();
  hil::test::Process bench(
      {HIL_RIG, "bench-timing", "--rate-hz", "1000", "--seconds", "2", "--rounds", "1",
       "--report-json", dir + "/bench.json", "--histogram-file", dir + "/both.hist"},
      dir + "/bench.log");
  ASSERT_EQ(bench.wait(60s), 0) << hil::test::read_file(dir + "/bench.log");
  std::ifstream jin(dir + "/bench.json");
  const json j = json::parse(jin);
  for (const char* k : {"p50_us", "p99_us", "p999_us", "max_us"}) {
    EXPECT_GT(j["ratio"][k].get<double>(), 0.0) << k;
  }
  // Like for like by default: the rig's loop skips missed periods after an overrun, as
  // cyclictest does.
  EXPECT_EQ(j["config"]["rig_overrun_policy"], "skip");
  EXPECT_TRUE(j["rig"]["skipped_periods"].is_number_unsigned());
  for (std::size_t col = 0; col < 2; ++col) {
    const char* who = col == 0 ? "rig" : "cyclictest";
    std::ifstream hin(dir + "/both.hist");
    const auto h = hil::rt::read_cyclictest_histogram(hin, "both.hist", col);
    const uint64_t total = std::accumulate(h.bins.begin(), h.bins.end(), h.overflow);
    EXPECT_EQ(total, j[who]["samples"].get<uint64_t>()) << who;
    EXPECT_GT(total, 500u) << who << ": about 1 s at 1 kHz";
    EXPECT_EQ(h.max_us, static_cast<int64_t>(j[who]["max_us"].get<double>())) << who;
  }
  EXPECT_NE(hil::test::read_file(dir + "/bench.log").find("ratio rig/cyclictest"),
            std::string::npos);
}

}  // namespace
