// RigLoop judges the quantity its config names (from the plant's registry entry), and the report
// carries that quantity's name and unit beside the old *_deg keys. The loop is driven cycle by
// cycle on this thread (no DUT: the pendulum falls with zero duty).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <vector>

#include "hil/link/framed_link.hpp"
#include "hil/link/serial_port.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rig/rig_loop.hpp"
#include "hil/rig/rig_report.hpp"
#include "hil/rt/clock.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct LoopRun {
  hil::rig::RigLoopResults results;
  hil::rig::RigLoopConfig config;
};

// 0.3 s of plant time from 5 deg with nothing driving the motor.
LoopRun run_cycles(
    hil::plant::JudgedFn judged,
    std::array<hil::plant::JudgedFn, hil::rig::RigLoopConfig::kMaxReported> reported = {}) {
  hil::plant::RwpParams params;
  params.initial_state = {5 * kDeg, 0, 0, 0};
  hil::plant::ReactionWheelPendulum plant(params);
  hil::link::FramedLink link(hil::link::SerialPort::create_pty_master(115200));
  auto telemetry = std::make_unique<hil::rig::TelemetryQueue>();
  auto events = std::make_unique<hil::rig::EventQueue>();
  hil::rig::RigLoopConfig cfg;
  cfg.wait_for_dut_ns = 0;
  cfg.judged = judged;
  cfg.reported = reported;
  cfg.settle_window_start_s = 0.1;
  hil::rig::RigLoop loop(cfg, plant, link, *telemetry, *events);
  loop.on_start();
  for (uint64_t k = 0; k < 3000; ++k) {
    hil::rt::CycleInfo info;
    info.cycle = info.period_index = k;
    info.woke_ns = info.deadline_ns = hil::rt::monotonic_ns();
    loop.on_cycle(info);
  }
  return {loop.results(), cfg};
}

double constant_quarter_rad(const hil::plant::Plant&) noexcept {
  return -0.25;
}

TEST(RigJudging, TheRegistrysAngleFromUprightIsJudged) {
  const auto& judged = hil::plant::find_plant("rwp").judged;
  const LoopRun r = run_cycles(judged.value);
  EXPECT_NEAR(r.results.plant_time_s, 0.3, 1e-9);
  // Falling from 5 deg: the maximum is the angle at the end, above the start.
  EXPECT_GT(r.results.max_abs_angle_rad, 5 * kDeg);
  EXPECT_GT(r.results.max_abs_angle_window_rad, 5 * kDeg);
  EXPECT_NEAR(r.results.last_time_above_threshold_s, 0.3, 1e-3);
}

TEST(RigJudging, TheConfiguredFunctionAndThresholdAreWhatIsJudged) {
  const LoopRun r = run_cycles(&constant_quarter_rad);
  EXPECT_DOUBLE_EQ(r.results.max_abs_angle_rad, 0.25);
  EXPECT_DOUBLE_EQ(r.results.max_abs_angle_window_rad, 0.25);
  const LoopRun none = run_cycles(nullptr);  // not judged: the figures stay at their initial values
  EXPECT_EQ(none.results.max_abs_angle_rad, 0.0);
  EXPECT_EQ(none.results.last_time_above_threshold_s, -1.0);
}

TEST(RigJudging, ReportNamesTheQuantityAndKeepsTheDegreeKeys) {
  const auto& judged = hil::plant::find_plant("two_wheeled_robot").judged;
  hil::rig::RunDescription run;
  run.plant = "two_wheeled_robot";
  run.judged_quantity = judged.name;
  run.judged_unit = judged.report_unit;
  run.judged_report_scale = judged.report_scale;
  hil::rig::RigLoopResults loop;
  loop.max_abs_angle_window_rad = 0.01;
  loop.max_abs_angle_rad = 0.1;
  loop.plant_time_s = 6.0;  // past the settle window (5 s)
  hil::rig::RigLoopConfig cfg;
  cfg.judged = judged.value;
  cfg.judged_threshold = judged.default_threshold;
  const auto j = hil::rig::make_report(run, loop, hil::rt::LoopStats{}, hil::link::LinkStats{},
                                       hil::rig::TelemetryFigures{}, hil::rig::RigEventLog{}, cfg);
  const auto& b = j["balance"];
  EXPECT_EQ(b["quantity"], "body pitch from upright");
  EXPECT_EQ(b["unit"], "deg");
  EXPECT_NEAR(b["threshold"].get<double>(), 1.0, 1e-12);  // the robot's
  EXPECT_NEAR(b["max_abs_window"].get<double>(), 0.01 / kDeg, 1e-9);
  EXPECT_NEAR(b["max_abs_angle_window_deg"].get<double>(), 0.01 / kDeg, 1e-9);
  EXPECT_NEAR(b["threshold_deg"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(b["max_abs_angle_deg"].get<double>(), 0.1 / kDeg, 1e-9);
  const std::string text = hil::rig::report_to_text(j);
  EXPECT_NE(text.find("max |body pitch from upright| after t=5.0 s: 0.573 deg"), std::string::npos)
      << text;
  // A run that ended (e.g. Ctrl-C) before the window has no window figure, not a 0.
  loop.plant_time_s = 2.0;
  const std::string early = hil::rig::report_to_text(
      hil::rig::make_report(run, loop, hil::rt::LoopStats{}, hil::link::LinkStats{},
                            hil::rig::TelemetryFigures{}, hil::rig::RigEventLog{}, cfg));
  EXPECT_NE(early.find("after t=5.0 s: not reached (the run ended before it)"), std::string::npos)
      << early;
}

double constant_minus_two(const hil::plant::Plant&) noexcept {
  return -2.0;
}

TEST(RigJudging, ThePlantsFurtherQuantitiesAreReportedAsTheirLargestMagnitude) {
  const LoopRun r = run_cycles(nullptr, {&constant_minus_two, &constant_quarter_rad});
  EXPECT_DOUBLE_EQ(r.results.reported_max_abs[0], 2.0);
  EXPECT_DOUBLE_EQ(r.results.reported_max_abs[1], 0.25);
  EXPECT_EQ(r.results.reported_max_abs[2], 0.0);

  hil::rig::RunDescription run;
  run.reported = {{"a_m", "thing a", "m", false}, {"hits", "hits", "", true}};
  const auto j =
      hil::rig::make_report(run, r.results, hil::rt::LoopStats{}, hil::link::LinkStats{},
                            hil::rig::TelemetryFigures{}, hil::rig::RigEventLog{}, r.config);
  EXPECT_DOUBLE_EQ(j["plant_quantities"]["a_m"]["max_abs"].get<double>(), 2.0);
  EXPECT_EQ(j["plant_quantities"]["a_m"]["unit"], "m");
  EXPECT_DOUBLE_EQ(j["plant_quantities"]["hits"]["max_abs"].get<double>(), 0.25);
  const std::string text = hil::rig::report_to_text(j);
  EXPECT_NE(text.find("plant       : max |thing a| 2 m; hits: 0"), std::string::npos) << text;
}

TEST(RigJudging, TheCartReportsItsTravelAndEndStopHitsAndTheRobotItsWheelTravel) {
  const auto& cart = hil::plant::find_plant("cart_pendulum");
  ASSERT_EQ(cart.reported.size(), 2u);
  EXPECT_EQ(cart.reported[0].key, "cart_position_m");
  EXPECT_EQ(cart.reported[1].key, "end_stop_hits");
  EXPECT_TRUE(cart.reported[1].is_count);
  const auto robot =
      hil::plant::make_plant("two_wheeled_robot", std::filesystem::path(HIL_SOURCE_DIR) /
                                                      "config/plants/two_wheeled_robot.toml");
  const auto& r = hil::plant::entry_of(*robot).reported;
  ASSERT_EQ(r.size(), 1u);
  std::vector<double> x0(robot->state().size(), 0.0);
  x0[0] = 2.0;  // theta: two radians of wheel
  robot->reset(x0);
  EXPECT_NEAR(r[0].value(*robot), 2.0 * 0.0204, 1e-12);  // times the wheel radius
  EXPECT_TRUE(hil::plant::find_plant("rwp").reported.empty());
  static_assert(hil::rig::RigLoopConfig::kMaxReported >= 2);
}

// Issue 15: the link-peer events are counted in the report, a packed value is no duration
// (value_ms 0) and every event carries its description; the loop's peer figures are there.
TEST(RigReport, LinkPeerEventsAreCountedAndDescribed) {
  hil::rig::RigEventLog events;
  using Kind = hil::rig::RigEventKind;
  events.add({Kind::kLinkLoopedBack, 1, 0.1, 2'000'000});
  events.add({Kind::kDutRestarted, 2, 0.2, hil::rig::pack_value(5000, 40)});
  events.add({Kind::kDutSecondPeer, 3, 0.3, hil::rig::pack_value(900, 83)});
  hil::rig::RigLoopResults loop;
  loop.own_role_heartbeats = 7;
  loop.sensor_frames_received = 70;
  loop.dut_uptime_sequences = 2;
  loop.stale_answers = 3;
  const auto j = hil::rig::make_report(hil::rig::RunDescription{}, loop, hil::rt::LoopStats{},
                                       hil::link::LinkStats{}, hil::rig::TelemetryFigures{}, events,
                                       hil::rig::RigLoopConfig{});
  EXPECT_EQ(j["event_counts"]["link_looped_back"], 1);
  EXPECT_EQ(j["event_counts"]["dut_restarted"], 1);
  EXPECT_EQ(j["event_counts"]["dut_second_peer"], 1);
  EXPECT_EQ(j["link"]["own_role_heartbeats"], 7);
  EXPECT_EQ(j["link"]["sensor_frames_received"], 70);
  EXPECT_EQ(j["dut_latency"]["uptime_sequences"], 2);
  EXPECT_EQ(j["dut_latency"]["stale_answers"], 3);
  ASSERT_EQ(j["events"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["events"][0]["value_ms"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["events"][1]["value_ms"].get<double>(), 0.0);
  const std::string restarted = j["events"][1]["description"];
  EXPECT_NE(restarted.find("from 5.000 s (expected) to 0.040 s"), std::string::npos) << restarted;
  const std::string second = j["events"][2]["description"];
  EXPECT_NE(second.find("two DUTs on one link"), std::string::npos) << second;
}

}  // namespace
