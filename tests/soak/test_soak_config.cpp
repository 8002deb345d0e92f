#include <gtest/gtest.h>

#include <fstream>

#include "hil/soak/soak_config.hpp"
#include "process.hpp"

using namespace hil::soak;

namespace {

std::string write(const std::string& text) {
  const std::string path = hil::test::make_temp_dir() + "/soak.toml";
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  try {
    load_soak_config(write(text));
  } catch (const SoakConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SoakConfig, ReadsEveryKey) {
  const auto c = load_soak_config(
      write("[run]\nduration_s = 120\nsample_interval_s = 2\nrig_args = [\"--plant\", \"rwp\"]\n"
            "[analysis]\nwarmup_s = 10\ninterval_s = 30\nnote = \"loaded\"\n"
            "[thresholds]\nrss_slope_kib_per_h_max = 100\nrequire_clean_exit = false\n"));
  EXPECT_EQ(c.run.duration_s, 120);
  EXPECT_EQ(c.run.sample_interval_s, 2);
  ASSERT_EQ(c.run.rig_args.size(), 2u);
  EXPECT_EQ(c.analysis.warmup_s, 10);
  EXPECT_EQ(c.analysis.note, "loaded");
  EXPECT_EQ(c.thresholds.rss_slope_kib_per_h_max, 100);
  EXPECT_FALSE(c.thresholds.fd_growth_max.has_value());
  EXPECT_FALSE(c.thresholds.require_clean_exit);
}

TEST(SoakConfig, OutOfRangeNamesFileKeyAndRange) {
  const std::string e = error_of("[run]\nduration_s = 1\n");
  EXPECT_NE(e.find("soak.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("run.duration_s"), std::string::npos) << e;
  EXPECT_NE(e.find("[10, 1e7]"), std::string::npos) << e;
}

TEST(SoakConfig, UnknownKeyAndWrongTypeAreErrors) {
  EXPECT_NE(error_of("[thresholds]\nrss_slope_max = 1\n").find("thresholds.rss_slope_max"),
            std::string::npos);
  EXPECT_NE(error_of("[run]\nduration_s = \"long\"\n").find("run.duration_s"), std::string::npos);
  EXPECT_NE(error_of("[run]\nrig_args = [1, 2]\n").find("array of strings"), std::string::npos);
  EXPECT_NE(error_of("[run\n").find("line 1"), std::string::npos);
}

// Issue 15 (fuzzing): inputs that broke a header-only toml++ 3.3.0 with assertions; with the
// shipped library they are a syntax error naming the file (tests/rt has the details).
TEST(SoakConfig, InputsThatBrokeHeaderOnlyTomlPlusPlusNameTheFile) {
  for (const std::string& text : {std::string("\xCA\xA4"), std::string("[\n")}) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("soak.toml: line 1, column "), std::string::npos) << e;
    EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
  }
}
