// RigDirectory (status, statistics and events per rig, with sequence accounting and the rig
// filter) and the live view table drawn from it.
#include <string>

#include <gtest/gtest.h>

#include "hil/monitor/live_view.hpp"
#include "hil/monitor/rig_directory.hpp"

namespace {

using hil::monitor::EventSample;
using hil::monitor::LinkStatisticsSample;
using hil::monitor::RigDirectory;
using hil::monitor::RigStatusSample;
using hil::monitor::set_fixed;
using hil::monitor::TimingStatisticsSample;

LinkStatisticsSample link(const char* rig, uint64_t seq) {
  LinkStatisticsSample l;
  set_fixed(l.rig_name, rig);
  l.seq = seq;
  l.frames_sent = 1000 * (seq + 1);
  l.frames_received = 200 * (seq + 1);
  l.dut_latency_count = 200;
  l.dut_latency_p99_ns = 1'250'000;
  l.dut_period_count = 199;
  l.dut_period_p50_ns = 5'000'000;
  l.dut_period_p99_ns = 5'300'000;
  return l;
}

TEST(RigDirectory, KeepsNewestStatisticsAndCountsGapsPerTopic) {
  RigDirectory d;
  EXPECT_TRUE(d.accept(link("a", 0)));
  EXPECT_TRUE(d.accept(link("a", 1)));
  EXPECT_TRUE(d.accept(link("a", 4)));  // 2 and 3 lost
  EXPECT_TRUE(d.accept(link("a", 3)));  // late: does not replace the newest
  const auto& a = d.rigs().at("a");
  ASSERT_TRUE(a.link.has_value());
  EXPECT_EQ(a.link->seq, 4u);
  EXPECT_EQ(a.link_seq.gap_events(), 1u);
  EXPECT_EQ(a.link_seq.missing(), 1u);  // 3 arrived late, 2 is still missing
  TimingStatisticsSample t;
  set_fixed(t.rig_name, "b");
  EXPECT_TRUE(d.accept(t));
  EXPECT_EQ(d.rigs().size(), 2u);
  const auto j = d.report_json();
  EXPECT_EQ(j["rigs"]["a"]["link_samples"]["missing"], 1u);
  EXPECT_EQ(j["rigs"]["b"]["timing_samples"]["received"], 1u);
}

TEST(RigDirectory, FilterIgnoresOtherRigsOnEveryTopic) {
  RigDirectory d("mine");
  EXPECT_FALSE(d.accept(link("other", 0)));
  RigStatusSample s;
  set_fixed(s.rig_name, "other");
  EXPECT_FALSE(d.accept(s));
  EventSample e;
  set_fixed(e.rig_name, "other");
  EXPECT_FALSE(d.accept(e));
  set_fixed(e.rig_name, "mine");
  set_fixed(e.kind, "dut_silent");
  set_fixed(e.source, "rig");
  EXPECT_TRUE(d.accept(e));
  EXPECT_EQ(d.ignored(), 3u);
  ASSERT_EQ(d.rigs().size(), 1u);
  EXPECT_EQ(d.rigs().at("mine").events_total, 1u);
}

TEST(RigDirectory, EventSequencesAreCountedPerSource) {
  RigDirectory d;
  EventSample e;
  set_fixed(e.rig_name, "r");
  set_fixed(e.source, "rig");
  e.seq = 0;
  d.accept(e);
  set_fixed(e.source, "monitor:h:1");
  e.seq = 0;  // another writer: its own numbering, not a duplicate
  d.accept(e);
  set_fixed(e.source, "rig");
  e.seq = 2;  // rig event 1 lost
  d.accept(e);
  const auto j = d.report_json();
  EXPECT_EQ(j["rigs"]["r"]["events_total"], 3u);
  EXPECT_EQ(j["rigs"]["r"]["event_missing"], 1u);
}

TEST(LiveView, OneRowPerRigWithStateStatisticsAndLastEvent) {
  RigDirectory d;
  RigStatusSample s;
  set_fixed(s.rig_name, "bench-a");
  set_fixed(s.state, "running");
  d.accept(s);
  d.accept(link("bench-a", 0));
  d.accept(link("bench-b", 0));
  d.rig("bench-b").check_violations = 7;
  d.rig("bench-b").last_violation = "dut_response";
  hil::monitor::PortTableSample ports;  // bench-b's plant is known from its port table only
  set_fixed(ports.rig_name, "bench-b");
  set_fixed(ports.plant, "two_wheeled_robot");
  ASSERT_TRUE(d.accept(ports));
  hil::monitor::WindowSummary w;
  w.rate_hz = 1000;
  w.last_seq = 11999;
  const std::string text =
      hil::monitor::render_live_view({{"bench-a", w}}, d, 12.0, /*ansi=*/false);
  EXPECT_EQ(text.find("\x1b["), std::string::npos);  // no escapes when not a terminal
  EXPECT_NE(text.find("2 rig(s)"), std::string::npos) << text;
  const auto row_a = text.find("bench-a");
  const auto row_b = text.find("bench-b");
  ASSERT_NE(row_a, std::string::npos) << text;
  ASSERT_NE(row_b, std::string::npos) << text;
  const std::string a = text.substr(row_a, text.find('\n', row_a) - row_a);
  const std::string b = text.substr(row_b, text.find('\n', row_b) - row_b);
  EXPECT_NE(a.find("running"), std::string::npos) << a;
  EXPECT_NE(a.find("1000.0"), std::string::npos) << a;
  EXPECT_NE(a.find("11999"), std::string::npos) << a;
  EXPECT_NE(a.find("1000/200/0"), std::string::npos) << a;
  EXPECT_NE(a.find("1.25"), std::string::npos) << a;  // DUT response p99, ms
  EXPECT_NE(b.find("dut_response"), std::string::npos) << b;
  EXPECT_NE(b.find(" two_wheeled_robot "), std::string::npos) << b;
  EXPECT_NE(a.find(" ? "), std::string::npos) << a;  // plant not known
  EXPECT_NE(b.find(" 7 "), std::string::npos) << b;
  EXPECT_EQ(hil::monitor::render_live_view({}, d, 1.0, true).rfind("\x1b[H\x1b[2J", 0), 0u);
}

// Status samples of rig instances (RigStatus.instance_id) from their status writers.
RigStatusSample status(const char* rig, uint64_t instance, uint64_t writer, const char* state) {
  RigStatusSample s;
  set_fixed(s.rig_name, rig);
  s.instance_id = instance;
  s.writer_handle = writer;
  s.pid = static_cast<int32_t>(instance);
  set_fixed(s.state, state);
  return s;
}

TEST(RigDirectory, AWriterGoneWhileRunningIsLostOneGoneAfterStoppedIsNot) {
  RigDirectory d;
  d.accept(status("a", 1, 11, "running"));
  d.accept(status("b", 2, 22, "running"));
  d.accept(status("b", 2, 22, "stopped"));
  d.writers_gone({11, 22});
  EXPECT_TRUE(d.rigs().at("a").lost);
  EXPECT_TRUE(d.rigs().at("a").lost_now());
  EXPECT_FALSE(d.rigs().at("b").lost);
  const auto alerts = d.take_alerts();
  ASSERT_EQ(alerts.size(), 1u);
  EXPECT_EQ(hil::monitor::view(alerts[0].kind), "rig_lost");
  EXPECT_EQ(d.rigs().at("a").events.back().kind, alerts[0].kind);
  EXPECT_TRUE(d.report_json()["rigs"]["a"]["lost"].get<bool>());
  // The live view says so.
  const std::string table = hil::monitor::render_live_view({}, d, 1, false);
  EXPECT_NE(table.find("lost"), std::string::npos) << table;
}

TEST(RigDirectory, TwoRunningInstancesOfOneNameAreADuplicateARestartIsNot) {
  RigDirectory d;
  d.accept(status("a", 1, 11, "running"));
  d.accept(status("a", 1, 11, "stopped"));
  d.accept(status("a", 2, 12, "running"));  // restarted after a normal stop
  EXPECT_FALSE(d.rigs().at("a").duplicate_name);
  d.accept(status("a", 3, 13, "running"));  // a second rig with the same name
  EXPECT_TRUE(d.rigs().at("a").duplicate_name);
  EXPECT_NE(d.rigs().at("a").duplicate_text.find("0000000000000002"), std::string::npos)
      << d.rigs().at("a").duplicate_text;
  const auto alerts = d.take_alerts();
  ASSERT_EQ(alerts.size(), 1u);
  EXPECT_EQ(hil::monitor::view(alerts[0].kind), "duplicate_rig_name");
  EXPECT_EQ(d.report_json()["rigs"]["a"]["instances"].size(), 3u);
}

}  // namespace
