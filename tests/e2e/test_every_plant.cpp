// Every seed plant in the loop over a pty, from the paper's initial condition, with the plant's
// reference firmware (hil-fw --plant NAME --controller NAME) on the far side (issue 13).
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "e2e_support.hpp"
#include "process.hpp"
#include "rig_verdict.hpp"

namespace {

using hil::test::load_json;
using hil::test::Process;
using hil::test::unique_rig_name;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kPresets = HIL_SOURCE_DIR "/config/plants/";

struct PlantRun {
  std::string plant;
  std::string preset;      // file in config/plants/
  std::string controller;  // hil-fw --controller; empty: the plant's default
  double initial_deg = 0;
  double duration_s = 10;
  std::string balance_threshold;  // hil-rig --balance-threshold; empty: the plant's default
  int expected_exit = 0;          // hil-rig's verdict: 1 for a run that must fall
};

// Runs the rig with the firmware over a pty; returns the rig's JSON report (its exit code, the
// verdict of the plant's default criterion, asserted), or nothing when the rig was overloaded.
std::optional<json> run_plant(const PlantRun& p) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string preset = kPresets + p.preset;
  std::string fw =
      std::string(HIL_FW) + " --plant " + p.plant + " --plant-config " + preset + " --device {tty}";
  if (!p.controller.empty()) fw += " --controller " + p.controller;
  std::vector<std::string> argv = {HIL_RIG,
                                   "--rig-name",
                                   unique_rig_name(p.plant),
                                   "--plant",
                                   p.plant,
                                   "--plant-config",
                                   preset,
                                   "--link",
                                   "pty",
                                   "--dut-cmd",
                                   fw,
                                   "--duration",
                                   std::to_string(p.duration_s),
                                   "--initial-angle-deg",
                                   std::to_string(p.initial_deg),
                                   "--report-json",
                                   dir + "/rig.json"};
  if (!p.balance_threshold.empty()) {
    argv.insert(argv.end(), {"--balance-threshold", p.balance_threshold});
  }
  Process rig(argv, dir + "/rig.log");
  const int rc = rig.wait(120s);
  json r = load_json(dir + "/rig.json");
  if (hil::test::plant_not_judged(rc, r)) return std::nullopt;
  EXPECT_EQ(rc, p.expected_exit) << hil::test::read_file(dir + "/rig.log");
  return r;
}

// What every run must show whatever the plant did: a clean link and a DUT that kept answering.
void expect_clean_link(const json& r) {
  EXPECT_EQ(r["link"]["frames_bad"].get<uint64_t>(), 0u);
  EXPECT_EQ(r["event_counts"].value("dut_silent", 0u), 0u);
  EXPECT_FALSE(r["dut_plant"]["refused"].get<bool>());
  EXPECT_EQ(r["dut_plant"]["short_actuator_frames"].get<uint64_t>(), 0u);
}

TEST(PlantsInTheLoop, RwpSwingUpFromHangingIsUprightWithin15SecondsAndHeld) {
  const std::optional<json> run = run_plant({"rwp", "rwp.toml", "swing_up", 180.0, 20.0, ""});
  if (!run) return;
  const json& r = *run;
  SCOPED_TRACE(r.dump(2));
  const auto& b = r["balance"];
  EXPECT_GT(b["max_abs"].get<double>(), 179.0);                     // it started hanging
  EXPECT_GT(b["last_time_above_threshold_s"].get<double>(), 3.0);   // and had to swing up
  EXPECT_LT(b["last_time_above_threshold_s"].get<double>(), 15.0);  // upright for good by 15 s
  EXPECT_LT(b["max_abs_window"].get<double>(), 0.5);
  expect_clean_link(r);
}

TEST(PlantsInTheLoop, CartPendulumFirmwareBalancesFromThreeDegrees) {
  const std::optional<json> run =
      run_plant({"cart_pendulum", "cart_pendulum.toml", "", 3.0, 10.0, "0.4"});
  if (!run) return;
  const json& r = *run;
  SCOPED_TRACE(r.dump(2));
  const auto& b = r["balance"];
  EXPECT_DOUBLE_EQ(b["threshold"].get<double>(), 0.4);  // --balance-threshold reached the report
  EXPECT_GT(b["max_abs"].get<double>(), 2.9);           // it started at 3 deg
  EXPECT_LT(b["max_abs"].get<double>(), 30.0);          // never reached the pendulum's stops
  EXPECT_LT(b["max_abs_window"].get<double>(), 0.4);
  EXPECT_LT(b["last_time_above_threshold_s"].get<double>(), 3.0);
  const auto& q = r["plant_quantities"];
  EXPECT_EQ(q["end_stop_hits"]["max_abs"].get<double>(), 0.0);  // no end stop was hit
  EXPECT_LT(q["cart_position_m"]["max_abs"].get<double>(), 0.2);
  expect_clean_link(r);
}

TEST(PlantsInTheLoop, RobotCorrectedFirmwareBalancesMotor2FromFiveDegrees) {
  const std::optional<json> run =
      run_plant({"two_wheeled_robot", "two_wheeled_robot_motor2.toml", "lqr", 5.0, 10.0, ""});
  if (!run) return;
  const json& r = *run;
  SCOPED_TRACE(r.dump(2));
  const auto& b = r["balance"];
  EXPECT_GT(b["max_abs"].get<double>(), 4.9);
  EXPECT_LT(b["max_abs"].get<double>(), 5.1);           // caught at once
  EXPECT_DOUBLE_EQ(b["threshold"].get<double>(), 1.0);  // the robot's (its encoders' quantum)
  EXPECT_LT(b["max_abs_window"].get<double>(), 1.0);    // the second half of the run
  EXPECT_LT(r["plant_quantities"]["wheel_travel_m"]["max_abs"].get<double>(), 0.05);
  expect_clean_link(r);
}

// The same with the MPU6050 as it comes (datasheet noise, out-of-box biases, battery ADC noise):
// the DUT sees what a real one would, and the corrected controller still holds. Within 1.5 deg,
// not the plant's 1 deg: the biases and noise widen its limit cycle (second half of the run,
// measured 2026-12-18: 0.40-0.78 deg in a plain build, 1.06 deg once in the ASan build beside
// other tests while the rig kept real time). A fall is hundreds of degrees.
TEST(PlantsInTheLoop, RobotCorrectedFirmwareBalancesMotor2WithANoisyBiasedImu) {
  const std::optional<json> run = run_plant(
      {"two_wheeled_robot", "two_wheeled_robot_motor2_noisy_imu.toml", "lqr", 5.0, 10.0, "1.5"});
  if (!run) return;
  const json& r = *run;
  SCOPED_TRACE(r.dump(2));
  const auto& b = r["balance"];
  EXPECT_LT(b["max_abs"].get<double>(), 5.2);
  EXPECT_DOUBLE_EQ(b["threshold"].get<double>(), 1.5);
  EXPECT_LT(b["max_abs_window"].get<double>(), 1.5);
  EXPECT_LT(r["plant_quantities"]["wheel_travel_m"]["max_abs"].get<double>(), 0.05);
  expect_clean_link(r);
}

// A reproduced finding of the paper, not a failure: its own discrete PID on motor 2 falls
// (docs/models.md "Why the motor-2 robot falls").
TEST(PlantsInTheLoop, RobotWithThePapersControllerFallsOnMotor2AsTheAnalysisSays) {
  const std::optional<json> run =
      run_plant({"two_wheeled_robot", "two_wheeled_robot_motor2.toml", "paper", 5.0, 5.0, "", 1});
  if (!run) return;
  const json& r = *run;
  SCOPED_TRACE(r.dump(2));
  const double max_deg = r["balance"]["max_abs"].get<double>();
  std::printf("reproduced: the paper's PID on motor 2 from 5 deg falls (max |pitch| %.0f deg)\n",
              max_deg);
  EXPECT_GT(max_deg, 60.0);
  expect_clean_link(r);
}

}  // namespace
