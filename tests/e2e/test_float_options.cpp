// Every floating-point option of every binary refuses NaN and +-inf, naming the option, before any
// work starts (issue 15: hil-rig ran with --duration nan and exited 0). The options are found in
// each program's --help (CLI11 prints FLOAT for them), so a new option is covered without editing
// this test.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "process.hpp"

namespace {

struct Program {
  std::vector<std::string> argv;  // the binary and its subcommand, if any
};

std::string run_and_read(std::vector<std::string> argv, int& status) {
  const std::string dir = hil::test::make_temp_dir();
  hil::test::Process p(std::move(argv), dir + "/out.log");
  status = p.wait(std::chrono::seconds(20));
  return hil::test::read_file(dir + "/out.log");
}

std::set<std::string> float_options(const Program& prog) {
  std::vector<std::string> argv = prog.argv;
  argv.emplace_back("--help");
  int status = -1;
  const std::string help = run_and_read(argv, status);
  EXPECT_EQ(status, 0) << help;
  std::set<std::string> out;
  const std::regex line(R"(^\s+(?:-\w,\s*)?(--[a-z0-9-]+)\s+FLOAT)");
  std::size_t start = 0;
  while (start < help.size()) {
    const std::size_t end = help.find('\n', start);
    const std::string l = help.substr(start, end == std::string::npos ? end : end - start);
    std::smatch m;
    if (std::regex_search(l, m, line)) out.insert(m[1]);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

TEST(FloatOptions, EveryBinaryRefusesNanAndInfinityNamingTheOption) {
  const std::vector<Program> programs = {
      {{HIL_RIG}},
      {{HIL_RIG, "bench-timing"}},
      {{HIL_FW}},
      {{HIL_MONITOR}},
      {{HIL_SOAK, "run"}},
      {{HIL_SOAK, "report"}},
      {{HIL_MODEL, "linearize"}},
      {{HIL_MODEL, "c2d"}},
      {{HIL_MODEL, "lqr"}},
      {{HIL_MODEL, "tf"}},
      {{HIL_MODEL, "sim"}},
  };
  std::size_t checked = 0;
  for (const Program& prog : programs) {
    const std::set<std::string> options = float_options(prog);
    if (prog.argv.size() == 1 && prog.argv[0] == std::string(HIL_RIG)) {
      // The options issue 15 found accepting NaN: a --help format change that hides FLOAT (and so
      // every option from this test) must not pass.
      for (const char* named :
           {"--duration", "--dut-timeout-ms", "--sensor-rate-hz", "--initial-angle-deg"}) {
        EXPECT_EQ(options.count(named), 1u) << named << " not found as FLOAT in hil-rig --help";
      }
    }
    for (const std::string& option : options) {
      for (const char* bad : {"nan", "inf", "-inf"}) {
        std::vector<std::string> argv = prog.argv;
        argv.push_back(option);
        argv.emplace_back(bad);
        int status = -1;
        const std::string out = run_and_read(argv, status);
        SCOPED_TRACE(prog.argv.back() + " " + option + " " + bad);
        EXPECT_EQ(status, 2) << out;
        EXPECT_NE(out.find(option), std::string::npos) << out;
        EXPECT_NE(out.find("is not a number"), std::string::npos) << out;
        ++checked;
      }
    }
  }
  RecordProperty("options_times_values", static_cast<int>(checked));
}

}  // namespace
