// RigTopicsWriter -> RigTopicsReader in one process over Cyclone DDS (config/dds-loopback.xml):
// every field of the four rig topics survives the IDL mapping; the writer numbers the samples and
// fills in the rig name; status and events are transient-local (a reader created after the write
// still gets them), the statistics are volatile.
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "hil/link/ports.hpp"
#include "hil/monitor/dds_config.hpp"
#include "hil/monitor/port_table.hpp"
#include "hil/monitor/rig_topics_reader.hpp"
#include "hil/monitor/rig_topics_writer.hpp"
#include "hil/monitor/telemetry_publisher.hpp"
#include "hil/monitor/telemetry_subscriber.hpp"

namespace hil::monitor {
namespace {

using namespace std::chrono_literals;

std::vector<uint64_t*> counters(LinkStatisticsSample& l) {
  return {&l.frames_sent,
          &l.frames_received,
          &l.frames_bad,
          &l.tx_dropped,
          &l.hangups,
          &l.sensor_frames_sent,
          &l.actuator_frames,
          &l.actuator_frames_lost,
          &l.unmatched_actuator_frames,
          &l.sensor_frames_interval,
          &l.actuator_frames_interval,
          &l.actuator_lost_interval,
          &l.frames_bad_interval,
          &l.dut_latency_count};
}

// Takes from reader until pred(out) or 10 s.
template <class Sample, class Pred>
std::vector<Sample> take_until(RigTopicsReader& reader, const std::string& rig, Pred pred) {
  std::vector<Sample> all, mine;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!pred(mine) && std::chrono::steady_clock::now() < deadline) {
    all.clear();
    reader.take(all);
    for (const auto& s : all) {
      if (view(s.rig_name) == rig) mine.push_back(s);
    }
    std::this_thread::sleep_for(20ms);
  }
  return mine;
}

TEST(RigTopicsRoundTrip, EveryFieldOfEveryTopicAndLateJoinersGetStatusAndEvents) {
  use_dds_config(HIL_DDS_LOOPBACK_CONFIG);
  const std::string rig = "topics-" + std::to_string(::getpid());
  TelemetryPublisher pub(rig);  // owns the writing participant
  RigTopicsWriter writer(pub.participant(), rig, "rig");

  RigStatusSample st;
  set_fixed(st.state, "running");
  set_fixed(st.host, "host-x");
  st.pid = 4242;
  set_fixed(st.plant, "rwp");
  set_fixed(st.link, "pty");
  set_fixed(st.link_path, "/dev/pts/9");
  set_fixed(st.dut_command, std::string(200, 'c'));  // longer than string<159>: truncated
  st.loop_rate_hz = 10000;
  st.sensor_rate_hz = 1000;
  st.telemetry_rate_hz = 500;
  st.duration_s = 12.5;
  st.rt_fully_granted = true;
  ASSERT_TRUE(writer.publish(st));
  EventSample ev;
  set_fixed(ev.kind, "dut_silent");
  set_fixed(ev.check, "none");
  ev.time_ns = 77;
  ev.sim_time_s = 1.5;
  ev.value = 51.5;
  ev.limit = 50;
  set_fixed(ev.text, "silent for 51.5 ms");
  ASSERT_TRUE(writer.publish(ev));
  ASSERT_TRUE(writer.publish(ev));

  // Created after the writes: transient-local status and events still arrive.
  TelemetrySubscriber sub(0, rig);
  RigTopicsReader reader(sub.participant());
  const auto statuses =
      take_until<RigStatusSample>(reader, rig, [](const auto& v) { return !v.empty(); });
  ASSERT_EQ(statuses.size(), 1u);
  const RigStatusSample& s = statuses[0];
  EXPECT_EQ(view(s.state), "running");
  EXPECT_EQ(view(s.host), "host-x");
  EXPECT_EQ(s.pid, 4242);
  // The writer's random instance id (duplicate rig names) and the writer's handle (lost rigs).
  EXPECT_NE(s.instance_id, 0u);
  EXPECT_EQ(s.instance_id, writer.instance_id());
  EXPECT_NE(s.writer_handle, 0u);
  EXPECT_EQ(view(s.plant), "rwp");
  EXPECT_EQ(view(s.link), "pty");
  EXPECT_EQ(view(s.link_path), "/dev/pts/9");
  EXPECT_EQ(view(s.dut_command), std::string(159, 'c'));
  EXPECT_EQ(s.loop_rate_hz, 10000);
  EXPECT_EQ(s.sensor_rate_hz, 1000);
  EXPECT_EQ(s.telemetry_rate_hz, 500);
  EXPECT_EQ(s.duration_s, 12.5);
  EXPECT_TRUE(s.rt_fully_granted);
  EXPECT_EQ(s.seq, 0u);
  const auto events =
      take_until<EventSample>(reader, rig, [](const auto& v) { return v.size() >= 2; });
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].seq, 0u);
  EXPECT_EQ(events[1].seq, 1u);
  EXPECT_EQ(view(events[0].source), "rig");
  EXPECT_EQ(view(events[0].kind), "dut_silent");
  EXPECT_EQ(view(events[0].check), "none");
  EXPECT_EQ(events[0].time_ns, 77);
  EXPECT_EQ(events[0].sim_time_s, 1.5);
  EXPECT_EQ(events[0].value, 51.5);
  EXPECT_EQ(events[0].limit, 50);
  EXPECT_EQ(view(events[0].text), "silent for 51.5 ms");

  // Volatile statistics: written now that the reader is matched.
  ASSERT_TRUE(pub.wait_for_reader(10s, ReaderInterest::kThisRigOnly));
  std::this_thread::sleep_for(200ms);  // the other readers of the participant match as well
  TimingStatisticsSample t;
  t.rig_time_ns = 1;
  t.interval_ns = 2;
  t.cycles_total = 3;
  t.overruns_total = 4;
  t.overruns_interval = 5;
  t.skipped_periods_total = 6;
  t.wakeup_p50_ns = 7;
  t.wakeup_p99_ns = 8;
  t.wakeup_max_ns = 9;
  t.wakeup_max_total_ns = 10;
  t.telemetry_drained = 11;
  t.telemetry_queue_drops = 12;
  t.telemetry_published = 13;
  t.telemetry_publish_errors = 14;
  t.snapshot_queue_drops = 15;
  ASSERT_TRUE(writer.publish(t));
  LinkStatisticsSample l;
  uint64_t next = 100;
  for (uint64_t* f : counters(l)) *f = next++;
  l.rig_time_ns = 1;
  l.interval_ns = 2;
  l.dut_latency_p50_ns = 3;
  l.dut_latency_p99_ns = 4;
  l.dut_latency_max_ns = 5;
  l.dut_period_count = 6;
  l.dut_period_min_ns = 7;
  l.dut_period_p01_ns = 8;
  l.dut_period_p50_ns = 9;
  l.dut_period_p99_ns = 10;
  l.dut_period_max_ns = 11;
  l.dut_alive = true;
  l.link_up = true;
  ASSERT_TRUE(writer.publish(l));
  const auto ts =
      take_until<TimingStatisticsSample>(reader, rig, [](const auto& v) { return !v.empty(); });
  ASSERT_EQ(ts.size(), 1u);
  TimingStatisticsSample expect_t = t;
  set_fixed(expect_t.rig_name, rig);
  EXPECT_EQ(std::memcmp(&ts[0], &expect_t, sizeof t), 0);
  const auto ls =
      take_until<LinkStatisticsSample>(reader, rig, [](const auto& v) { return !v.empty(); });
  ASSERT_EQ(ls.size(), 1u);
  const LinkStatisticsSample& g = ls[0];
  EXPECT_EQ(view(g.rig_name), rig);
  EXPECT_EQ(g.seq, 0u);
  LinkStatisticsSample copy = g;
  next = 100;
  for (uint64_t* f : counters(copy)) EXPECT_EQ(*f, next++);
  EXPECT_EQ(g.dut_latency_p50_ns, 3);
  EXPECT_EQ(g.dut_latency_p99_ns, 4);
  EXPECT_EQ(g.dut_latency_max_ns, 5);
  EXPECT_EQ(g.dut_period_count, 6u);
  EXPECT_EQ(g.dut_period_min_ns, 7);
  EXPECT_EQ(g.dut_period_p01_ns, 8);
  EXPECT_EQ(g.dut_period_p50_ns, 9);
  EXPECT_EQ(g.dut_period_p99_ns, 10);
  EXPECT_EQ(g.dut_period_max_ns, 11);
  EXPECT_TRUE(g.dut_alive);
  EXPECT_TRUE(g.link_up);
}

// hil_ports: transient-local, so a reader created after the write (a monitor started late) gets
// the table; every member of every port survives the IDL mapping and the table still validates.
TEST(RigTopicsRoundTrip, PortTableReachesALateReaderIntact) {
  use_dds_config(HIL_DDS_LOOPBACK_CONFIG);
  const std::string rig = "ports-" + std::to_string(::getpid());
  TelemetryPublisher pub(rig);
  RigTopicsWriter writer(pub.participant(), rig, "rig");
  using link::PortKind;
  std::vector<link::PortDescriptor> sensors;
  for (int i = 0; i < 12; ++i) {
    const auto kind = i % 3 == 0 ? PortKind::kQuadratureCounts
                                 : (i % 3 == 1 ? PortKind::kAdcCode : PortKind::kImuRegister);
    sensors.push_back({"s", kind, static_cast<uint8_t>(10 + i), "m/s^2", 0.5 + i, -i,
                       static_cast<int8_t>(i % 2 == 0 ? 1 : -1), "words"});
  }
  std::vector<std::string> names;
  for (int i = 0; i < 12; ++i) names.push_back("port_" + std::to_string(i));
  for (int i = 0; i < 12; ++i)
    sensors[static_cast<std::size_t>(i)].name = names[static_cast<std::size_t>(i)];
  const std::vector<link::PortDescriptor> actuators(
      12, {"wheel_duty", PortKind::kPwmDuty, 16, "1", 1.0 / 32767, 0, 1, ""});
  const std::vector<std::string_view> states = {"theta_rad", "theta_dot_rad_s", "phi_rad"};
  const PortTableSample sent =
      make_port_table("two_wheeled_robot", 0xdeadbeef, states, sensors, actuators, 2);
  ASSERT_TRUE(writer.publish(sent));

  TelemetrySubscriber sub(0, rig);
  RigTopicsReader reader(sub.participant());
  const auto got =
      take_until<PortTableSample>(reader, rig, [](const auto& v) { return !v.empty(); });
  ASSERT_EQ(got.size(), 1u);
  const PortTableSample& t = got[0];
  EXPECT_EQ(validate(t), "");
  EXPECT_EQ(view(t.rig_name), rig);
  EXPECT_EQ(view(t.plant), "two_wheeled_robot");
  EXPECT_EQ(t.port_table_hash, 0xdeadbeefu);
  ASSERT_EQ(t.state_count, 3u);
  EXPECT_EQ(view(t.state_names[1]), "theta_dot_rad_s");
  EXPECT_EQ(t.judged_state, 2u);
  ASSERT_EQ(t.sensor_count, 12u);
  ASSERT_EQ(t.actuator_count, 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    const PortSample& p = t.sensors[i];
    EXPECT_EQ(view(p.name), names[i]);
    EXPECT_EQ(view(p.unit), "m/s^2");
    EXPECT_EQ(p.kind, static_cast<uint8_t>(sensors[i].kind));
    EXPECT_EQ(p.width_bits, 10 + i);
    EXPECT_EQ(p.scale, 0.5 + static_cast<double>(i));
    EXPECT_EQ(p.zero_code, -static_cast<int32_t>(i));
    EXPECT_EQ(p.sign, i % 2 == 0 ? 1 : -1);
    EXPECT_EQ(view(t.actuators[i].name), "wheel_duty");
  }
  PortTableSample expect = sent;
  set_fixed(expect.rig_name, rig);
  EXPECT_EQ(describe(t), describe(expect));
}

}  // namespace
}  // namespace hil::monitor
