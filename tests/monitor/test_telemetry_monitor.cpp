#include "hil/monitor/telemetry_monitor.hpp"

#include <cstring>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"

namespace hil::monitor {
namespace {

ReceivedTelemetry make(const char* rig, uint64_t seq, int64_t rig_time_ns, int64_t rx_ns) {
  ReceivedTelemetry r;
  std::strncpy(r.rig_name.data(), rig, kMaxRigNameLength);
  r.sample.seq = seq;
  r.sample.rig_time_ns = rig_time_ns;
  r.receive_time_ns = rx_ns;
  return r;
}

constexpr int64_t kMs = 1'000'000;

TEST(TelemetryMonitor, FilterIgnoresOtherRigs) {
  TelemetryMonitor m("a");
  EXPECT_TRUE(m.accept(make("a", 0, 0, 1)));
  EXPECT_FALSE(m.accept(make("b", 0, 0, 1)));
  EXPECT_EQ(m.received(), 1u);
  EXPECT_EQ(m.ignored(), 1u);
  EXPECT_EQ(m.rigs().count("b"), 0u);
}

TEST(TelemetryMonitor, AllEndedNeedsEveryRigSeen) {
  TelemetryMonitor m;
  EXPECT_FALSE(m.all_ended());  // nothing seen yet
  m.accept(make("a", 0, 0, 1));
  m.accept(make("b", 0, 0, 1));
  ReceivedTelemetry last = make("a", 1, 1, 2);
  last.sample.end_of_run = true;
  m.accept(last);
  EXPECT_FALSE(m.all_ended());
  last = make("b", 1, 1, 2);
  last.sample.end_of_run = true;
  m.accept(last);
  EXPECT_TRUE(m.all_ended());
}

TEST(TelemetryMonitor, ReportCountsGapsAndLatency) {
  TelemetryMonitor m;
  for (uint64_t s : {0, 1, 2, 5, 6, 6}) {
    const int64_t t = static_cast<int64_t>(s) * kMs;  // 1 kHz
    m.accept(make("rig", s, t, t + 50'000));          // 50 us rig -> monitor
  }
  const nlohmann::json j = m.report_json("end_of_run", 1.5, 0);
  const nlohmann::json& r = j.at("rigs").at("rig");
  EXPECT_EQ(j.at("ended_by"), "end_of_run");
  EXPECT_EQ(j.at("samples_received"), 6u);
  EXPECT_EQ(r.at("samples_received"), 6u);
  EXPECT_EQ(r.at("first_seq"), 0u);
  EXPECT_EQ(r.at("last_seq"), 6u);
  EXPECT_EQ(r.at("gap_events"), 1u);
  EXPECT_EQ(r.at("missing_samples"), 2u);
  EXPECT_EQ(r.at("duplicates"), 1u);
  EXPECT_EQ(r.at("latency_ns").at("max"), 50'000);
  EXPECT_EQ(r.at("latency_ns").at("count"), 6u);
  EXPECT_NEAR(r.at("rate_hz").get<double>(), 5.0 / 6e-3, 1e-6);  // 6 samples over 6 ms of rig time

  const std::string text = m.report_text("end_of_run", 1.5, 0);
  EXPECT_NE(text.find("gaps 1 (2 missing)"), std::string::npos) << text;
}

TEST(TelemetryMonitor, SecondSummaryShowsWindowValues) {
  TelemetryMonitor m;
  for (uint64_t s = 0; s < 100; ++s) {
    ReceivedTelemetry r = make("rig", s, static_cast<int64_t>(s) * 10 * kMs, 0);
    r.receive_time_ns = static_cast<int64_t>(s) * 10 * kMs;
    r.sample.state_count = 1;
    r.sample.state[0] = (s == 40) ? -std::numbers::pi / 4 : 0.1;  // -45 deg is the largest angle
    r.sample.wakeup_latency_max_ns = (s == 70) ? 400'000 : 10'000;
    r.sample.overruns_total = s / 10;
    r.sample.dut_latency_last_ns = 31'200;
    r.sample.dut_alive = true;
    m.accept(r);
  }
  const std::vector<std::string> lines = m.close_second(1000 * kMs);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("[rig] 100.0 Hz seq 99 gaps 0 (0 missing)"), std::string::npos)
      << lines[0];
  EXPECT_NE(lines[0].find("45.00 deg"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("wake max 400.0 us"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("overruns 9"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("dut lat 31.2 us alive"), std::string::npos) << lines[0];

  // The next window starts empty.
  const std::vector<std::string> next = m.close_second(2000 * kMs);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_NE(next[0].find("[rig] 0.0 Hz"), std::string::npos) << next[0];
  EXPECT_NE(next[0].find("|angle| max -"), std::string::npos) << next[0];
}

// The angle is the state the rig's port table names (the cart's theta is state 2, the robot's
// psi state 1), wrapped to +-180 deg (a pendulum that went round is upright again). A port table
// alone is no telemetry: the monitor still waits for samples.
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(TelemetryMonitor, TheSummaryAngleIsTheJudgedStateWrapped) {
  TelemetryMonitor m;
  m.set_judged_state("cart", 2);
  EXPECT_FALSE(m.any_received());
  for (uint64_t s = 0; s < 10; ++s) {
    ReceivedTelemetry r = make("cart", s, static_cast<int64_t>(s) * 10 * kMs, 0);
    r.sample.state_count = 4;
    r.sample.state[0] = 0.3;                                  // x_m: not an angle
    r.sample.state[2] = 2.0 * std::numbers::pi + 0.1 * kDeg;  // theta, once round
    m.accept(r);
  }
  const std::vector<std::string> lines = m.close_second(1000 * kMs);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("|angle| max 0.10 deg"), std::string::npos) << lines[0];
  m.set_judged_state("cart", 5);  // beyond the samples' states: no angle
  ReceivedTelemetry r = make("cart", 10, 100 * kMs, 0);
  r.sample.state_count = 4;
  m.accept(r);
  EXPECT_NE(m.close_second(2000 * kMs)[0].find("|angle| max -"), std::string::npos);
}

TEST(TelemetryMonitor, EndedRigWithoutNewSamplesIsNotPrinted) {
  TelemetryMonitor m;
  ReceivedTelemetry r = make("rig", 0, 0, 0);
  r.sample.end_of_run = true;
  m.accept(r);
  EXPECT_EQ(m.close_second(kMs).size(), 1u);
  EXPECT_TRUE(m.close_second(2 * kMs).empty());
}

TEST(RigStatistics, LateSampleDoesNotOverwriteNewerCounters) {
  RigStatistics st;
  TelemetrySample s;
  s.seq = 5;
  s.frames_sent = 50;
  st.add(s, 0);
  s.seq = 4;
  s.frames_sent = 40;
  st.add(s, 0);
  EXPECT_EQ(st.latest().frames_sent, 50u);
  EXPECT_EQ(st.sequence().late(), 1u);
}

TEST(RigStatistics, AddDoesNotAllocate) {
  RigStatistics st;
  TelemetrySample s;
  s.state_count = 1;
  hil::test::reset_counted_allocations();
  hil::test::start_counting_this_thread();
  for (uint64_t i = 0; i < 10000; ++i) {
    s.seq = i;
    s.rig_time_ns = static_cast<int64_t>(i) * 100'000;
    st.add(s, s.rig_time_ns + 20'000);
  }
  st.close_window(10000 * 100'000);
  hil::test::stop_counting_this_thread();
  EXPECT_EQ(hil::test::counted_allocations(), 0u);
  EXPECT_EQ(st.sequence().received(), 10000u);
}

}  // namespace
}  // namespace hil::monitor
