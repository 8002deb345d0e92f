#include "example_run_reports.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "hil/link/framed_link.hpp"
#include "hil/rig/event_log.hpp"
#include "hil/rig/histogram_json.hpp"
#include "hil/rig/rig_loop.hpp"
#include "hil/rig/rig_report.hpp"
#include "hil/rt/latency_histogram.hpp"
#include "hil/rt/periodic_loop.hpp"

namespace hil::rig::test {
namespace {

using nlohmann::json;

constexpr double kRateHz = 100, kDurationS = 10;

// A deterministic spread of latencies around base_us (a sum of sines: no random state).
void fill(rt::LatencyHistogram& h, double base_us, double spread_us, int n) {
  for (int i = 0; i < n; ++i) {
    const double wobble = std::sin(i * 0.37) * std::sin(i * 0.011) + 0.3 * std::sin(i * 1.7);
    const double tail = i % 997 == 0 ? 8.0 : 1.0;  // a few late ones
    const double us = std::max(0.4 * base_us, base_us + spread_us * wobble * tail);
    h.record(static_cast<int64_t>(us * 1e3));
  }
}

json trace_json() {
  const int n = static_cast<int>(kDurationS * kRateHz);
  std::vector<double> t, angle_deg, duty, theta, theta_dot, wheel, wheel_pos;
  for (int i = 0; i < n; ++i) {
    const double ts = i / kRateHz;
    const double a = 5.0 * std::exp(-0.35 * ts) * std::cos(2 * std::numbers::pi * 0.8 * ts);
    t.push_back(ts);
    angle_deg.push_back(a);
    duty.push_back(std::clamp(-0.08 * a, -1.0, 1.0));
    theta.push_back(a * std::numbers::pi / 180);
    theta_dot.push_back(i ? (theta[i] - theta[i - 1]) * kRateHz : 0.0);
    wheel.push_back(40 * std::sin(0.4 * ts) * std::exp(-0.1 * ts));
    wheel_pos.push_back(ts * 3.0);
  }
  return {{"time_s", t},
          {"judged", {{"name", "angle from upright"}, {"unit", "deg"}, {"values", angle_deg}}},
          {"duty", {{"names", {"motor_duty"}}, {"values", {duty}}}},
          {"state",
           {{"names", {"theta_rad", "theta_dot_rad_s", "wheel_speed_rad_s", "wheel_angle_rad"}},
            {"values", {theta, theta_dot, wheel, wheel_pos}}}}};
}

json criteria_json() {
  return json::array({{{"name", "settle"},
                       {"kind", "settle"},
                       {"description", "|angle from upright| within 0.5 deg from t=2 s to the end"},
                       {"judged", true},
                       {"passed", false},
                       {"measured", 2.46},
                       {"limit", 0.5},
                       {"unit", "deg"},
                       {"first_violation_s", 2.34},
                       {"message", "still swinging at 2.5 deg after the impulse"}},
                      {{"name", "never_fall"},
                       {"kind", "max_abs"},
                       {"description", "|angle from upright| below 15 deg throughout"},
                       {"judged", true},
                       {"passed", true},
                       {"measured", 5.0},
                       {"limit", 15.0},
                       {"unit", "deg"},
                       {"first_violation_s", -1},
                       {"message", ""}},
                      {{"name", "dut_latency_p99"},
                       {"kind", "latency_percentile"},
                       {"description", "DUT latency p99 below 2000 us"},
                       {"judged", true},
                       {"passed", true},
                       {"measured", 612.0},
                       {"limit", 2000.0},
                       {"unit", "us"},
                       {"first_violation_s", -1},
                       {"message", ""}}});
}

json timeline_json() {
  return json::array({{{"time_s", 3.0},
                       {"end_time_s", 3.05},
                       {"kind", "torque_impulse"},
                       {"target", "pendulum"},
                       {"description", "0.02 N m for 50 ms"}},
                      {{"time_s", 6.5},
                       {"end_time_s", -1},
                       {"kind", "encoder_glitch"},
                       {"target", "pendulum encoder"},
                       {"description", "+40 counts once"}}});
}

}  // namespace

json rig_only_report(const std::string& plant) {
  RunDescription run;
  run.rig_name = "bench-1";
  run.plant = plant;
  run.plant_config = "config/plants/" + plant + ".toml";
  run.link = "pty";
  run.link_path = "/dev/pts/7";
  run.dut_command = "hil-fw --device {tty}";
  run.duration_s = kDurationS;
  run.loop_rate_hz = 10000;
  run.sensor_rate_hz = 1000;
  run.telemetry_rate_hz = 1000;
  run.initial_angle_rad = 5 * std::numbers::pi / 180;
  run.rt_fully_granted = true;
  RigLoopResults loop;
  fill(loop.dut_latency, 450, 120, 10000);
  loop.actuator_frames = loop.sensor_frames = 10000;
  loop.heartbeats_received = 100;
  loop.plant_steps = 100000;
  loop.plant_started = true;
  loop.plant_time_s = kDurationS;
  loop.max_abs_angle_rad = 5 * std::numbers::pi / 180;
  rt::LoopStats timing;
  timing.cycles = 100000;
  fill(timing.wakeup_latency, 12, 6, 100000);
  fill(timing.exec_time, 3, 1, 100000);
  link::LinkStats link;
  link.frames_sent = 10100;
  link.frames_received = 10100;
  link.bytes_sent = 252500;
  link.bytes_received = 181800;
  RigEventLog events;
  events.add({RigEventKind::kPlantStarted, 1'000'000, 0.0, 0});
  events.add({RigEventKind::kDutFirstFrame, 1'200'000, 0.0, 0});
  RigLoopConfig config;
  json r = make_report(run, loop, timing, link, TelemetryFigures{}, events, config);
  r["histograms"] = {{"dut_latency", histogram_buckets_json(loop.dut_latency)},
                     {"dut_period", histogram_buckets_json([] {
                        rt::LatencyHistogram h;
                        fill(h, 1000, 40, 10000);
                        return h;
                      }())},
                     {"wakeup_latency", histogram_buckets_json(timing.wakeup_latency)}};
  return r;
}

json example_run_report() {
  json r = rig_only_report("rwp");
  r["scenario"] = {{"name", "rwp_lqr_5deg_impulse"},
                   {"file", "config/scenarios/rwp/lqr_5deg_impulse.toml"},
                   {"description", "LQR from 5 deg, a torque impulse at 3 s, an encoder glitch"}};
  r["verdict"] = {
      {"passed", false}, {"exit_code", 1}, {"reason", "criterion failed"}, {"wall_time_s", 10.4}};
  r["criteria"] = criteria_json();
  r["timeline"] = timeline_json();
  r["trace"] = trace_json();
  return r;
}

json passing_run_report(const std::string& name) {
  json r = example_run_report();
  r["scenario"]["name"] = name;
  r["verdict"] = {{"passed", true}, {"exit_code", 0}, {"reason", "passed"}, {"wall_time_s", 10.2}};
  for (auto& c : r["criteria"]) {
    c["passed"] = true;
    c["measured"] = 0.2;
    c["first_violation_s"] = -1;
  }
  return r;
}

json unjudged_run_report() {
  json r = rig_only_report("cart");
  r.erase("histograms");
  r["scenario"] = {{"name", "cart_swing_up"},
                   {"file", "config/scenarios/cart/swing_up.toml"},
                   {"description", "swing-up from hanging"}};
  r["verdict"] = {
      {"passed", false}, {"exit_code", 3}, {"reason", "dut never answered"}, {"wall_time_s", 2.0}};
  r["criteria"] = json::array({{{"name", "settle"},
                                {"kind", "settle"},
                                {"judged", false},
                                {"passed", false},
                                {"limit", 0.5},
                                {"unit", "deg"},
                                {"first_violation_s", -1},
                                {"message", "the plant never started"}}});
  return r;
}

json hostile_names_run_report() {
  json r = example_run_report();
  r["rig"]["plant"] = "rwp<&\"'>";
  r["scenario"]["name"] = "a<b & \"c\" 'd'>\x01\x1f\r";
  r["scenario"]["description"] = "]]> </system-out> <script>alert(1)</script>";
  r["criteria"][0]["name"] = "settle<&\"'>";
  r["criteria"][0]["message"] = std::string("bad byte \xff, bell \x07, tab\tok");
  r["criteria"][0]["kind"] = "settle\"kind'";
  r["timeline"][0]["kind"] = "impulse<&>";
  r["trace"]["state"]["names"][0] = "theta<&\"'>";
  return r;
}

}  // namespace hil::rig::test
