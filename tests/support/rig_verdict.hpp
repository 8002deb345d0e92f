#pragma once
// hil-rig's exit code is its verdict (docs/exit-codes.md). A test that runs the rig for something
// other than the plant's behaviour (the monitor, the link's peers, systemd, a leak) checks it
// with these: a rig error, a void or silent DUT, or a signal still fails the test.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace hil::test {

// Why the rig judged nothing that needs real time, from its report's real_time section; empty
// when it kept real time (at most 1 % of its cycles while the plant ran were late).
inline std::string rig_overload(const nlohmann::json& report) {
  const auto& rt = report.value("real_time", nlohmann::json::object());
  if (rt.value("kept", true)) return {};
  return "rig overloaded: " + std::to_string(rt.value("late_cycles", uint64_t{0})) + " of " +
         std::to_string(rt.value("cycles", uint64_t{0})) + " cycles late";
}

// For a test that judges the plant: true when the rig exited 3 because the host overloaded it
// (the physics is then neither passed nor failed), recorded as the test's plant_verdict.
inline bool plant_not_judged(int rc, const nlohmann::json& report) {
  const std::string why = rig_overload(report);
  if (rc != 3 || why.empty()) return false;
  ::testing::Test::RecordProperty("plant_verdict", "NOT JUDGED: " + why);
  std::printf("plant verdict NOT JUDGED: %s\n", why.c_str());
  return true;
}

// Exit 0; 3 because the host overloaded the rig (then nothing about the plant or the DUT's
// timing was judged, as neither passed nor failed); or 1 when only the plant's criteria failed
// (the test kills or stops the firmware, runs it under strace, or beside other tests on 2
// cores).
inline ::testing::AssertionResult verdict_not_about_the_plant(int rc,
                                                              const nlohmann::json& report) {
  if (rc == 0) return ::testing::AssertionSuccess();
  const auto verdict = report.value("verdict", nlohmann::json::object());
  if (rc == 3 && !rig_overload(report).empty()) {
    std::printf("rig verdict not judged (%s)\n", rig_overload(report).c_str());
    return ::testing::AssertionSuccess();
  }
  if (rc == 1 && verdict.value("reason", "") == "criterion failed") {
    bool only_plant = true;
    for (const auto& c : report.value("criteria", nlohmann::json::array())) {
      const std::string kind = c.value("kind", "");
      const bool on_plant = kind == "settle" || kind == "bound" || kind == "end_state" ||
                            kind == "must_fall" || kind == "must_trip";
      if (c.value("judged", false) && c["passed"] == false && !on_plant) only_plant = false;
    }
    if (only_plant) {
      std::printf("rig verdict failed on the plant, not judged here: %s\n",
                  verdict.value("detail", "").c_str());
      return ::testing::AssertionSuccess();
    }
  }
  return ::testing::AssertionFailure() << "hil-rig exit " << rc << ": " << verdict.dump();
}

}  // namespace hil::test
