// Scenario files are read strictly (every error names file, key and range, and nothing runs),
// criteria are measured as docs/scenarios.md says, and the verdict's exit code follows the table.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <utility>

#include "hil/plant/registry.hpp"
#include "hil/rig/criteria.hpp"
#include "hil/rig/scenario.hpp"
#include "hil/rig/verdict.hpp"
#include "hil/rt/config_error.hpp"
#include "hil/rt/exit_codes.hpp"

namespace {

std::string write_scenario(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name + ".toml";
  std::ofstream(path) << text;
  return path;
}

const std::string kHeader =
    "[scenario]\nplant = \"rwp\"\nduration_s = 10\n[dut]\ncmd = \"hil-fw --device {tty}\"\n";

// The ConfigError's text for a scenario made of the header and `rest`.
std::string error_of(const std::string& name, const std::string& rest) {
  const std::string file = write_scenario(name, kHeader + rest);
  try {
    (void)hil::rig::load_scenario(file);
  } catch (const hil::rt::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << name << ": no error";
  return "";
}

TEST(ScenarioFile, AGoodFileIsReadWithItsEventsAndCriteria) {
  const std::string file = write_scenario(
      "good", kHeader +
                  "[[event]]\nkind = \"sensor_offset\"\nat_s = 3\nduration_s = 1\nchannel = "
                  "\"pendulum_angle\"\noffset_counts = 40\n"
                  "[[event]]\nkind = \"link_drop\"\nat_s = 2\ndrop = 1\nof = 3\ndirection = "
                  "\"from_dut\"\n"
                  "[[criterion]]\nkind = \"settle\"\ntolerance = 0.5\nfrom_s = 2\n");
  const hil::rig::Scenario s = hil::rig::load_scenario(file);
  EXPECT_EQ(s.name, "good");
  EXPECT_EQ(s.plant, "rwp");
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_EQ(s.events[0].kind, hil::rig::FaultKind::kSensorOffset);
  EXPECT_EQ(*s.events[0].value, 40.0);
  EXPECT_EQ(s.events[1].count, 1u);
  EXPECT_EQ(s.events[1].of, 3u);
  EXPECT_EQ(s.events[1].direction, hil::rig::LinkDirection::kFromDut);
  EXPECT_EQ(s.events[1].duration_s, -1.0);  // to the end
  ASSERT_EQ(s.criteria.size(), 1u);
  EXPECT_EQ(s.criteria[0].limit, 0.5);
  EXPECT_EQ(s.criteria[0].from_s, 2.0);
}

TEST(ScenarioFile, EachErrorNamesTheKeyAndWhatIsAllowed) {
  struct Case {
    const char* name;
    std::string rest;
    std::string key, allowed;
  };
  const std::vector<Case> cases = {
      {"unknown_section", "[faults]\nx = 1\n", "faults", "[scenario]"},
      {"unknown_key",
       "[[event]]\nkind = \"sensor_offset\"\nat_s = 1\nchannel = \"a\"\n"
       "offset_counts = 1\nofset = 2\n",
       "event[0].ofset", "offset_counts"},
      {"bad_kind", "[[event]]\nkind = \"sensor_melt\"\nat_s = 1\n", "event[0].kind",
       "\"sensor_offset\""},
      {"nan_time", "[[event]]\nkind = \"link_down\"\nat_s = nan\n", "event[0].at_s", "[0, 10]"},
      {"after_end", "[[event]]\nkind = \"link_down\"\nat_s = 11\n", "event[0].at_s", "[0, 10]"},
      {"inf_value", "[[event]]\nkind = \"sensor_gain\"\nat_s = 1\nchannel = \"a\"\ngain = inf\n",
       "event[0].gain", "[-100, 100]"},
      {"missing_value", "[[event]]\nkind = \"duty_clamp\"\nat_s = 1\n", "event[0].limit_duty",
       "[0, 1]"},
      {"drop_of", "[[event]]\nkind = \"link_drop\"\nat_s = 1\ndrop = 3\nof = 2\n", "event[0].of",
       "[3, 1e6]"},
      {"spike_duration",
       "[[event]]\nkind = \"sensor_spike\"\nat_s = 1\nduration_s = 1\nchannel = \"a\"\n"
       "spike_counts = 5\n",
       "event[0].duration_s", "instantaneous"},
      {"corrupt_from_dut",
       "[[event]]\nkind = \"link_corrupt\"\nat_s = 1\ndirection = \"from_dut\"\n",
       "event[0].direction", "to_dut"},
      {"hang_up_one_way",
       "[[event]]\nkind = \"link_down\"\nat_s = 1\nhang_up = true\ndirection = \"to_dut\"\n",
       "event[0].direction", "both"},
      {"hang_up_not_bool", "[[event]]\nkind = \"link_down\"\nat_s = 1\nhang_up = 1\n",
       "event[0].hang_up", "true"},
      {"prbs_amplitude", "[[event]]\nkind = \"duty_prbs\"\nat_s = 1\namplitude_duty = 0\n",
       "event[0].amplitude_duty", "(0, 1]"},
      {"prbs_hold",
       "[[event]]\nkind = \"duty_prbs\"\nat_s = 1\namplitude_duty = 0.1\nhold_s = nan\n",
       "event[0].hold_s", "(0, 10]"},
      {"criterion_range", "[[criterion]]\nkind = \"frame_loss\"\nmax_ratio = 2\n",
       "criterion[0].max_ratio", "[0, 1]"},
      {"criterion_twice",
       "[[criterion]]\nkind = \"settle\"\ntolerance = 1\n[[criterion]]\nkind = \"settle\"\n"
       "tolerance = 2\n",
       "criterion[1].name", "unique"},
      {"missing_duration", "", "", ""},
  };
  for (const Case& c : cases) {
    if (std::string(c.name) == "missing_duration") continue;
    const std::string e = error_of(c.name, c.rest);
    EXPECT_NE(e.find(c.key), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.allowed), std::string::npos) << c.name << ": " << e;
  }
  const std::string file = write_scenario("no_duration", "[scenario]\nplant = \"rwp\"\n");
  EXPECT_THROW((void)hil::rig::load_scenario(file), hil::rt::ConfigError);
}

TEST(ScenarioFile, ChannelsAndLinkKindsAreCheckedAgainstThePlantAndTheLink) {
  const std::string file =
      write_scenario("channels", kHeader +
                                     "[[event]]\nkind = \"sensor_offset\"\nat_s = 1\nchannel = "
                                     "\"wheel_speed\"\noffset_counts = 1\n[[event]]\nkind = "
                                     "\"link_garbage\"\nat_s = 1\nbytes = 100\n");
  hil::rig::Scenario s = hil::rig::load_scenario(file);
  hil::rig::PlantPorts ports;
  ports.sensors = {"pendulum_angle", "motor_shaft_angle"};
  try {
    (void)hil::rig::compile_events(s, ports, 1e-4, true);
    ADD_FAILURE() << "unknown channel accepted";
  } catch (const hil::rt::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("event[0].channel"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pendulum_angle, motor_shaft_angle"), std::string::npos);
  }
  s.events[0].channel = "motor_shaft_angle";
  const auto compiled = hil::rig::compile_events(s, ports, 1e-4, true);
  EXPECT_EQ(compiled[0].channel, 1);
  EXPECT_EQ(compiled[0].start_step, 10'000);
  EXPECT_THROW((void)hil::rig::compile_events(s, ports, 1e-4, false), hil::rt::ConfigError)
      << "garbage bytes on a CAN link";
}

// A parameter change names one of the plant's parameters and stays in its range; the error says
// which parameters exist, or the range, with the file and the key.
TEST(ScenarioFile, AParameterChangeIsCheckedAgainstThePlantsParameterAndItsRange) {
  const auto with = [](const std::string& channel, const std::string& value) {
    return write_scenario("parameter", kHeader +
                                           "[[event]]\nkind = \"parameter_change\"\nat_s = "
                                           "1\nchannel = \"" +
                                           channel + "\"\nvalue = " + value + "\n");
  };
  hil::rig::PlantPorts ports;
  ports.parameters = {{"supply_V", 0.0, 1000.0}, {"payload_kg", 0.0, 10.0}};
  const auto error = [&](const std::string& file) {
    try {
      (void)hil::rig::compile_events(hil::rig::load_scenario(file), ports, 1e-4, true);
    } catch (const hil::rt::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string unknown = error(with("mass_kg", "1"));
  EXPECT_NE(unknown.find("parameter.toml: event[0].channel = \"mass_kg\""), std::string::npos)
      << unknown;
  EXPECT_NE(unknown.find("allowed supply_V, payload_kg"), std::string::npos) << unknown;
  const std::string range = error(with("payload_kg", "11"));
  EXPECT_NE(range.find("event[0].value = 11: out of range for payload_kg; allowed [0, 10]"),
            std::string::npos)
      << range;
  const auto compiled =
      hil::rig::compile_events(hil::rig::load_scenario(with("payload_kg", "2")), ports, 1e-4, true);
  ASSERT_EQ(compiled.size(), 1u);
  EXPECT_EQ(compiled[0].channel, 1);
  EXPECT_EQ(compiled[0].value, 2.0);
  EXPECT_NE(error(with("supply_V", "nan")).find("event[0].value = nan"), std::string::npos);
}

// ---- criteria and verdicts

TEST(Criteria, SettleBoundEndAndFallAreMeasuredWithTheFirstViolation) {
  using hil::rig::CriterionKind;
  std::vector<hil::rig::CriterionSpec> specs(4);
  specs[0] = {CriterionKind::kSettle, "settle", "", "", -1, 1.0, 2.0};
  specs[1] = {CriterionKind::kBound, "bound", "", "", -1, 3.0};
  specs[2] = {CriterionKind::kEndState, "end", "", "", -1, 0.1};
  specs[3] = {CriterionKind::kMustFall, "fall", "", "", -1, 4.5};
  // judged in "deg" = 10 x the internal unit: limits 0.1, 0.3, 0.01 and 0.45 internal.
  hil::rig::CriteriaTracker t(specs, 10.0);
  const double state[1] = {0};
  for (int k = 0; k <= 40; ++k) {  // |q| = 0.5 at t=0, decaying to 0, a bump to 0.2 at t=3
    const double ts = k * 0.1;
    const double q = k == 30 ? 0.2 : 0.5 * std::exp(-ts);
    t.on_plant_step(ts, q, state, 1, nullptr, 0);
  }
  hil::rig::RunFigures f;
  f.plant_time_s = 4.0;
  const auto j = hil::rig::judge_criteria(specs, t, f, "angle", "deg", {"x_m"});
  EXPECT_FALSE(j[0]["passed"].get<bool>());  // the bump: 2 deg > 1 deg at t=3
  EXPECT_NEAR(j[0]["measured"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(j[0]["first_violation_s"].get<double>(), 3.0, 1e-12);
  EXPECT_FALSE(j[1]["passed"].get<bool>());  // 5 deg at t=0 > 3 deg
  EXPECT_NEAR(j[1]["first_violation_s"].get<double>(), 0.0, 1e-12);
  EXPECT_TRUE(j[2]["passed"].get<bool>());  // 0.5 e^-4 * 10 = 0.09 deg at the end
  EXPECT_TRUE(j[3]["passed"].get<bool>());  // reached 5 deg >= 4.5 at t=0
}

TEST(Criteria, ANotReachedWindowIsNotJudged) {
  std::vector<hil::rig::CriterionSpec> specs(1);
  specs[0].kind = hil::rig::CriterionKind::kSettle;
  specs[0].limit = 1;
  specs[0].from_s = 5;
  hil::rig::CriteriaTracker t(specs, 1.0);
  t.on_plant_step(1.0, 100.0, nullptr, 0, nullptr, 0);
  hil::rig::RunFigures f;
  f.plant_time_s = 1.0;
  const auto j = hil::rig::judge_criteria(specs, t, f, "angle", "deg", {});
  EXPECT_FALSE(j[0]["judged"].get<bool>());
  EXPECT_TRUE(j[0]["passed"].is_null());
}

// A loop that ran late (woke 1 ms or more after its release, or skipped a period) on more than
// 1 % of the cycles while the plant ran: nothing that needs the closed loop in real time is judged,
// neither as passed nor as failed; the host's own criterion and the link's still are. Overruns
// alone (late by less than 1 ms) and skips before the plant started do not count.
TEST(Criteria, AnOverloadedLoopJudgesOnlyTheHostAndTheLink) {
  using hil::rig::CriterionKind;
  std::vector<hil::rig::CriterionSpec> specs(3);
  specs[0] = {CriterionKind::kSettle, "balanced", "", "", -1, 1.0, 0.0};
  specs[1] = {CriterionKind::kOverruns, "overruns", "", "", -1, 5.0};
  specs[2] = {CriterionKind::kLinkErrors, "link", "", "", -1, 0.0};
  // 1000 steps; every step overran (by 0.9 ms); `late` of them woke 1 ms late, `skips` skipped.
  const auto judge = [&](int late, int skips) {
    hil::rig::CriteriaTracker t(specs, 1.0);
    const uint64_t skipped_before_start = 50;
    for (int k = 0; k < 1000; ++k) {
      const double ts = k * 1e-3;
      t.on_plant_step(ts, 0.0, nullptr, 0, nullptr, 0);
      const int64_t latency_ns = k < late ? hil::rig::kLateCycleNs : 900'000;
      const uint64_t skipped = skipped_before_start + static_cast<uint64_t>(std::min(k, skips));
      t.on_loop_cycle(ts, latency_ns, static_cast<uint64_t>(k), skipped);
    }
    hil::rig::RunFigures f;
    f.plant_time_s = 1.0;
    f.overruns = 999;
    return std::pair{hil::rig::judge_criteria(specs, t, f, "angle", "deg", {}), t.late_cycles()};
  };
  const auto [kept, kept_late] = judge(5, 5);  // 10 late of 1005 releases: judged
  EXPECT_EQ(kept_late, 10u);
  EXPECT_TRUE(kept[0]["judged"].get<bool>()) << kept.dump(2);
  EXPECT_TRUE(kept[0]["passed"].get<bool>());
  EXPECT_FALSE(kept[1]["passed"].get<bool>());                            // 999 > 5
  EXPECT_NEAR(kept[1]["first_violation_s"].get<double>(), 0.006, 1e-12);  // 6 overruns at k=6
  const auto [late, late_count] = judge(6, 5);                            // 11 of 1005: 1.09 %
  EXPECT_EQ(late_count, 11u);
  EXPECT_FALSE(late[0]["judged"].get<bool>()) << late.dump(2);
  EXPECT_TRUE(late[0]["passed"].is_null());
  EXPECT_NE(late[0]["message"].get<std::string>().find("overloaded (11 of its 1005"),
            std::string::npos)
      << late[0]["message"];
  EXPECT_TRUE(late[1]["judged"].get<bool>());
  EXPECT_TRUE(late[2]["judged"].get<bool>());
  EXPECT_TRUE(late[2]["passed"].get<bool>());
}

TEST(Criteria, TheOverrunsCriterionIsViolatedWhereTheCountCrossesItsLimit) {
  std::vector<hil::rig::CriterionSpec> specs(1);
  specs[0] = {hil::rig::CriterionKind::kOverruns, "overruns", "", "", -1, 3.0};
  hil::rig::CriteriaTracker t(specs, 1.0);
  for (uint64_t k = 0; k < 10; ++k) {
    t.on_plant_step(static_cast<double>(k), 0.0, nullptr, 0, nullptr, 0);
    t.on_loop_cycle(static_cast<double>(k), 0, k, 0);  // one more each step: 4 > 3 at t=4
  }
  hil::rig::RunFigures f;
  f.overruns = 9;
  const auto j = hil::rig::judge_criteria(specs, t, f, "angle", "deg", {});
  EXPECT_FALSE(j[0]["passed"].get<bool>());
  EXPECT_NEAR(j[0]["first_violation_s"].get<double>(), 4.0, 1e-12);
}

nlohmann::json report_with(nlohmann::json criteria, uint64_t actuator_frames = 100) {
  return {{"dut_latency", {{"actuator_frames", actuator_frames}}},
          {"dut_plant", {{"refused", false}, {"refused_actuator_frames", 0}}},
          {"dut_peer", {{"looped_back", false}, {"second_peer", false}}},
          {"dut_process", {{"status", "exited with status 127"}}},
          {"criteria", std::move(criteria)}};
}
nlohmann::json criterion(bool judged, bool passed) {
  return {{"name", "c"},
          {"judged", judged},
          {"passed", judged ? nlohmann::json(passed) : nlohmann::json()},
          {"message", "m"},
          {"first_violation_s", judged && !passed ? 2.5 : -1.0}};
}

TEST(Verdict, ExitCodesFollowTheTable) {
  using hil::rig::decide_verdict;
  const hil::rig::RunEndFacts done;
  EXPECT_EQ(decide_verdict(report_with({criterion(true, true)}), done).exit_code, 0);
  const auto failed = decide_verdict(report_with({criterion(true, false)}), done);
  EXPECT_EQ(failed.exit_code, hil::rt::kExitFailed);
  EXPECT_NE(failed.detail.find("t=2.500 s"), std::string::npos) << failed.detail;
  EXPECT_EQ(decide_verdict(report_with({criterion(false, false)}), done).exit_code,
            hil::rt::kExitNotJudged);
  // One criterion not judged is no pass, even when the others passed; a failure still wins.
  EXPECT_EQ(
      decide_verdict(report_with({criterion(true, true), criterion(false, false)}), done).exit_code,
      hil::rt::kExitNotJudged);
  EXPECT_EQ(decide_verdict(report_with({criterion(false, false), criterion(true, false)}), done)
                .exit_code,
            hil::rt::kExitFailed);
  const auto silent = decide_verdict(report_with({criterion(true, true)}, 0), done);
  EXPECT_EQ(silent.exit_code, hil::rt::kExitPeerMissing);
  EXPECT_NE(silent.detail.find("127"), std::string::npos) << silent.detail;
  hil::rig::RunEndFacts interrupted;
  interrupted.interrupted = true;
  EXPECT_EQ(decide_verdict(report_with({criterion(true, false)}), interrupted).exit_code,
            hil::rt::kExitInterrupted);
  interrupted.open_ended = true;  // --duration 0: a signal is its normal end
  EXPECT_EQ(decide_verdict(report_with({}), interrupted).exit_code, 0);
  hil::rig::RunEndFacts late;
  late.timed_out = true;
  EXPECT_EQ(decide_verdict(report_with({criterion(true, true)}), late).exit_code,
            hil::rt::kExitRuntimeError);
}

TEST(DefaultCriteria, APlainRunIsJudgedBalancedOverItsSecondHalf) {
  const auto c = hil::rig::default_criteria(10.0, 0.5);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, hil::rig::CriterionKind::kSettle);
  EXPECT_EQ(c[0].from_s, 5.0);
  EXPECT_EQ(c[0].limit, 0.5);
}

}  // namespace
