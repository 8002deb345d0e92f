// RigLoop driven cycle by cycle without a thread: a fake clock, a fake DUT link and a fake plant,
// each cycle's CycleInfo built here as PeriodicLoop would build it for a loop that wakes on time.
// Every assertion names exact cycles, times and counts.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <ostream>
#include <vector>

#include "fake_clock.hpp"
#include "fake_dut_link.hpp"
#include "fake_plant.hpp"
#include "hil/link/frames.hpp"
#include "hil/rig/rig_loop.hpp"

namespace {

using hil::link::ActuatorFrame;
using hil::link::Heartbeat;
using hil::link::SensorFrame;
using hil::monitor::LinkStatisticsSample;
using hil::monitor::TelemetrySample;
using hil::rig::RigLoopConfig;
using Kind = hil::rig::RigEventKind;

constexpr int64_t kPeriodNs = 100'000;  // RigLoopConfig's default plant_step_s
// on_start() runs at kStartNs; cycle k wakes at kStartNs + (k + 1) periods (see time_of).
constexpr int64_t kStartNs = 7'000'000'000;

struct Event {
  Kind kind;
  int64_t time_ns;
  int64_t value;
  bool operator==(const Event&) const = default;
};
void PrintTo(const Event& e, std::ostream* os) {
  *os << hil::rig::to_string(e.kind) << "@" << e.time_ns << "(" << e.value << ")";
}

// The loop with its fakes. Members are built in order: the loop last.
struct LoopRig {
  explicit LoopRig(const RigLoopConfig& cfg, std::size_t actuators = 1)
      : plant(actuators), loop(cfg, plant, link, *telemetry, *events, clock.clock()) {
    loop.attach_link_queue(link_stats.get());
  }

  static int64_t time_of(uint64_t cycle) {
    return kStartNs + static_cast<int64_t>(cycle + 1) * kPeriodNs;
  }
  void start() { loop.on_start(); }
  // Runs the cycles up to and including `last`, each woken on time (latency 0).
  void run_to(uint64_t last) {
    for (; next_cycle <= last; ++next_cycle) {
      hil::rt::CycleInfo info;
      info.cycle = next_cycle;
      info.period_index = next_cycle;
      info.deadline_ns = time_of(next_cycle);
      info.woke_ns = info.deadline_ns;
      clock.set_ns(info.woke_ns);
      loop.on_cycle(info);
    }
  }
  std::vector<Event> take_events() {
    std::vector<Event> out;
    hil::rig::RigEvent e;
    while (events->try_pop(e)) out.push_back(Event{e.kind, e.time_ns, e.value});
    return out;
  }
  std::vector<TelemetrySample> take_telemetry() {
    std::vector<TelemetrySample> out;
    TelemetrySample s;
    while (telemetry->try_pop(s)) out.push_back(s);
    return out;
  }
  std::vector<LinkStatisticsSample> take_link_stats() {
    std::vector<LinkStatisticsSample> out;
    LinkStatisticsSample s;
    while (link_stats->try_pop(s)) out.push_back(s);
    return out;
  }

  hil::test::FakeClock clock{kStartNs};
  hil::test::FakeDutLink link{clock};
  hil::test::FakePlant plant;
  std::unique_ptr<hil::rig::TelemetryQueue> telemetry =
      std::make_unique<hil::rig::TelemetryQueue>();
  std::unique_ptr<hil::rig::EventQueue> events = std::make_unique<hil::rig::EventQueue>();
  std::unique_ptr<hil::rig::LinkQueue> link_stats = std::make_unique<hil::rig::LinkQueue>();
  hil::rig::RigLoop loop;
  uint64_t next_cycle = 0;
};

std::unique_ptr<LoopRig> make_rig(const RigLoopConfig& cfg, std::size_t actuators = 1) {
  auto rig = std::make_unique<LoopRig>(cfg, actuators);
  rig->start();
  return rig;
}

ActuatorFrame answer(uint32_t dut_seq, uint32_t sensor_seq, double duty = 0.0) {
  ActuatorFrame a;
  a.dut_seq = dut_seq;
  a.sensor_seq = sensor_seq;
  a.channel_count = 1;
  a.duty_q15[0] = hil::link::duty_to_q15(duty);
  return a;
}
// The duty the plant gets for a commanded one (through Q15).
double wire(double duty) {
  return hil::link::duty_from_q15(hil::link::duty_to_q15(duty));
}

RigLoopConfig no_wait() {
  RigLoopConfig cfg;
  cfg.wait_for_dut_ns = 0;
  return cfg;
}

TEST(RigLoop, DutSilentAtTheFirstCycleMoreThanTheTimeoutAfterTheLastFrameAndBackAtTheNext) {
  RigLoopConfig cfg = no_wait();
  cfg.dut_timeout_ns = 5'000'000;  // 50 cycles
  auto rig = make_rig(cfg);
  const auto t = &LoopRig::time_of;
  EXPECT_EQ(rig->take_events(), (std::vector<Event>{{Kind::kPlantStarted, kStartNs, 0}}));

  rig->link.deliver_at(t(9), answer(0, 0, 0.5));
  rig->run_to(9);
  EXPECT_EQ(rig->take_events(), (std::vector<Event>{{Kind::kDutFirstFrame, t(9), 0}}));
  EXPECT_EQ(rig->plant.duty(), wire(0.5));

  // Cycle 59 is exactly dut_timeout_ns after the frame: not yet silent.
  rig->run_to(59);
  EXPECT_TRUE(rig->take_events().empty());
  EXPECT_EQ(rig->plant.last_step_duty(), wire(0.5));
  rig->run_to(60);
  EXPECT_EQ(rig->take_events(), (std::vector<Event>{{Kind::kDutSilent, t(60), t(60) - t(9)}}));
  EXPECT_EQ(rig->plant.last_step_duty(), 0.0);  // zeroed before that cycle's step

  // The next frame arrives 30 µs before cycle 80 wakes: back at cycle 80, at its receive time.
  const int64_t rx_ns = t(80) - 30'000;
  rig->link.deliver_at(rx_ns, answer(1, 7, -0.25));
  rig->run_to(79);
  EXPECT_TRUE(rig->take_events().empty());
  EXPECT_EQ(rig->plant.duty(), 0.0);
  rig->run_to(80);
  EXPECT_EQ(rig->take_events(), (std::vector<Event>{{Kind::kDutBack, rx_ns, rx_ns - t(9)}}));
  EXPECT_EQ(rig->plant.last_step_duty(), wire(-0.25));
  EXPECT_EQ(rig->loop.results().actuator_frames, 2u);
}

TEST(RigLoop, SilentDutKeepsItsLastDutyWithoutZeroDutyWhenSilent) {
  RigLoopConfig cfg = no_wait();
  cfg.dut_timeout_ns = 5'000'000;
  cfg.zero_duty_when_silent = false;
  auto rig = make_rig(cfg);
  rig->take_events();
  rig->link.deliver_at(LoopRig::time_of(9), answer(0, 0, 0.5));
  rig->run_to(60);
  EXPECT_EQ(rig->take_events(), (std::vector<Event>{{Kind::kDutFirstFrame, LoopRig::time_of(9), 0},
                                                    {Kind::kDutSilent, LoopRig::time_of(60),
                                                     LoopRig::time_of(60) - LoopRig::time_of(9)}}));
  rig->run_to(200);
  EXPECT_EQ(rig->plant.last_step_duty(), wire(0.5));
  EXPECT_EQ(rig->plant.steps(), 201u);
}

// Issue 13: a DUT that sends fewer channels than the plant has actuators is counted, and the
// channels it left out are driven at 0 (as the protocol decodes them), not at an old duty.
TEST(RigLoop, ActuatorFramesWithFewerChannelsThanThePlantAreCountedAndTheRestIsZero) {
  auto rig = make_rig(no_wait(), 2);
  ActuatorFrame both = answer(0, 0, 0.5);
  both.channel_count = 2;
  both.duty_q15[1] = hil::link::duty_to_q15(-0.25);
  rig->link.deliver_at(LoopRig::time_of(3), both);
  rig->run_to(5);
  EXPECT_EQ(rig->plant.duty(), wire(0.5));
  EXPECT_EQ(rig->plant.second_duty(), wire(-0.25));
  EXPECT_EQ(rig->loop.results().short_actuator_frames, 0u);
  rig->link.deliver_at(LoopRig::time_of(6), answer(1, 0, 0.75));  // one channel only
  rig->link.deliver_at(LoopRig::time_of(8), answer(2, 0, 0.75));
  rig->run_to(10);
  EXPECT_EQ(rig->plant.duty(), wire(0.75));
  EXPECT_EQ(rig->plant.second_duty(), 0.0);
  EXPECT_EQ(rig->loop.results().short_actuator_frames, 2u);
  EXPECT_EQ(rig->loop.results().actuator_frames, 3u);
}

TEST(RigLoop, PlantHoldsUntilTheFirstActuatorFrameWhileSensorFramesGoOut) {
  RigLoopConfig cfg;
  cfg.wait_for_dut_ns = 10'000'000;  // 100 cycles
  auto rig = make_rig(cfg);
  const int64_t rx_ns = LoopRig::time_of(30) - 1'000;
  rig->link.deliver_at(rx_ns, answer(0, 2, 0.1));
  rig->run_to(29);
  EXPECT_FALSE(rig->loop.plant_started());
  EXPECT_EQ(rig->plant.steps(), 0u);
  EXPECT_EQ(rig->loop.results().plant_steps, 0u);
  EXPECT_TRUE(rig->take_events().empty());
  // The frozen plant's sensor frame at cycle 0; nothing heard from the DUT yet, so the next
  // would be 100 ms later (UnheardDut... below).
  const auto sensors = rig->link.sent_of_type<SensorFrame>();
  ASSERT_EQ(sensors.size(), 1u);
  for (const auto& [time_ns, s] : sensors) EXPECT_EQ(s.counts[0], 0);

  rig->run_to(30);
  EXPECT_TRUE(rig->loop.plant_started());
  EXPECT_EQ(rig->plant.steps(), 1u);
  EXPECT_EQ(rig->plant.last_step_duty(), wire(0.1));
  EXPECT_EQ(rig->take_events(), (std::vector<Event>{{Kind::kDutFirstFrame, rx_ns, 0},
                                                    {Kind::kPlantStarted, rx_ns, 0}}));
  // Past wait_for_dut_ns: no time-out once the DUT has answered.
  rig->run_to(150);
  EXPECT_TRUE(rig->take_events().empty());
  EXPECT_EQ(rig->plant.steps(), 121u);
}

TEST(RigLoop, WaitForDutTimeoutStartsThePlantAtTheFirstCycleAfterWaitForDutNs) {
  RigLoopConfig cfg;
  cfg.wait_for_dut_ns = 10'000'000;
  auto rig = make_rig(cfg);
  // Cycle 99 wakes exactly wait_for_dut_ns after the start: still waiting.
  rig->run_to(99);
  ASSERT_EQ(LoopRig::time_of(99) - kStartNs, cfg.wait_for_dut_ns);
  EXPECT_FALSE(rig->loop.plant_started());
  EXPECT_EQ(rig->plant.steps(), 0u);
  EXPECT_TRUE(rig->take_events().empty());
  rig->run_to(100);
  EXPECT_TRUE(rig->loop.plant_started());
  EXPECT_TRUE(rig->loop.results().plant_started);
  EXPECT_EQ(rig->plant.steps(), 1u);
  EXPECT_EQ(rig->take_events(),
            (std::vector<Event>{{Kind::kDutWaitTimedOut, LoopRig::time_of(100), 0},
                                {Kind::kPlantStarted, LoopRig::time_of(100), 0}}));
  // A late DUT is a first frame, not a second start.
  rig->link.deliver_at(LoopRig::time_of(120), answer(0, 11));
  rig->run_to(120);
  EXPECT_EQ(rig->take_events(),
            (std::vector<Event>{{Kind::kDutFirstFrame, LoopRig::time_of(120), 0}}));
}

TEST(RigLoop, LostActuatorFramesAreForwardJumpsOfDutSeqNotRestarts) {
  RigLoopConfig cfg = no_wait();
  cfg.sensor_divider = 1;            // every sensor_seq below has been sent
  cfg.stats_period_ns = 10'000'000;  // link statistics at cycles 3, 103, 203
  auto rig = make_rig(cfg);
  // dut_seq per cycle: 6 -> 9 loses 2; 10 -> 3 is a restarted DUT; 4 -> 8 loses 3;
  // 8 -> 0xffffffff is backwards too; 0xffffffff -> 1 wraps and loses 1 (0).
  const std::vector<std::pair<uint64_t, uint32_t>> frames = {
      {10, 5}, {11, 6}, {12, 9}, {13, 10}, {14, 3}, {110, 4}, {111, 8}, {112, 0xffffffffu},
      {113, 1}};
  for (const auto& [cycle, dut_seq] : frames) {
    rig->link.deliver_at(LoopRig::time_of(cycle),
                         answer(dut_seq, static_cast<uint32_t>(cycle - 1)));
  }
  rig->run_to(203);
  const auto stats = rig->take_link_stats();
  ASSERT_EQ(stats.size(), 3u);
  EXPECT_EQ(stats[0].actuator_frames_lost, 0u);
  EXPECT_EQ(stats[1].actuator_frames, 5u);
  EXPECT_EQ(stats[1].actuator_frames_lost, 2u);
  EXPECT_EQ(stats[1].actuator_lost_interval, 2u);
  EXPECT_EQ(stats[2].actuator_frames, 9u);
  EXPECT_EQ(stats[2].actuator_frames_interval, 4u);
  EXPECT_EQ(stats[2].actuator_frames_lost, 6u);
  EXPECT_EQ(stats[2].actuator_lost_interval, 4u);
  EXPECT_EQ(stats[2].unmatched_actuator_frames, 0u);
  EXPECT_EQ(rig->loop.results().unmatched_actuator_frames, 0u);
}

TEST(RigLoop, ActuatorFramesNamingAnUnsentOrOverwrittenSensorFrameAreUnmatched) {
  RigLoopConfig cfg = no_wait();
  cfg.sensor_divider = 1;  // sensor frame k is sent at cycle k
  auto rig = make_rig(cfg);
  // Cycle 0 reads the link before its sensor frame 0 goes out: nothing to match yet.
  rig->link.deliver_at(LoopRig::time_of(0), answer(0, 0));
  rig->run_to(0);
  EXPECT_EQ(rig->loop.results().unmatched_actuator_frames, 1u);
  // By cycle 1030, frames 0..1029 went out; the ring of 1024 keeps 6..1029 (1030 replaces 6 only
  // after the link is read).
  const int64_t rx_ns = LoopRig::time_of(1030);
  for (uint32_t seq : {1029u, 6u, 5u, 2000u}) rig->link.deliver_at(rx_ns, answer(seq, seq));
  rig->run_to(1030);
  const auto& r = rig->loop.results();
  EXPECT_EQ(r.actuator_frames, 5u);
  EXPECT_EQ(r.unmatched_actuator_frames, 3u);  // 0 at cycle 0, 5 (overwritten), 2000 (never sent)
  EXPECT_EQ(r.dut_latency.count(), 2u);        // 1029 and 6
}

TEST(RigLoop, DutLatencyIsReceiveTimeMinusSendTimeOfTheNamedSensorFrame) {
  RigLoopConfig cfg = no_wait();
  cfg.stats_period_ns = 10'000'000;  // link statistics at cycles 3, 103
  auto rig = make_rig(cfg);
  rig->run_to(20);
  const auto sensors = rig->link.sent_of_type<SensorFrame>();
  ASSERT_EQ(sensors.size(), 3u);  // cycles 0, 10, 20
  const int64_t sent1_ns = sensors[1].first, sent2_ns = sensors[2].first;
  EXPECT_EQ(sent1_ns, LoopRig::time_of(10));
  EXPECT_EQ(sensors[1].second.rig_time_ns, sent1_ns);
  EXPECT_EQ(sensors[1].second.seq, 1u);
  EXPECT_EQ(sensors[2].second.seq, 2u);
  // Out of order: frame 2 answered first (at cycle 33), then frame 1 (at cycle 45).
  rig->link.deliver_at(sent2_ns + 1'234'567, answer(0, 2));
  rig->link.deliver_at(sent1_ns + 3'456'789, answer(1, 1));
  rig->run_to(103);
  std::vector<int64_t> last_latency_ns;  // telemetry at cycles 1, 11, ..., 101
  for (const auto& s : rig->take_telemetry()) last_latency_ns.push_back(s.dut_latency_last_ns);
  const std::vector<int64_t> expected = {
      -1, -1, -1, -1, 1'234'567, 3'456'789, 3'456'789, 3'456'789, 3'456'789, 3'456'789, 3'456'789};
  EXPECT_EQ(last_latency_ns, expected);
  EXPECT_EQ(rig->loop.results().dut_latency.count(), 2u);
  const auto stats = rig->take_link_stats();
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[1].dut_latency_count, 2u);
  EXPECT_EQ(stats[1].dut_latency_max_ns, 3'456'789);
  EXPECT_EQ(stats[1].dut_period_count, 1u);  // between the two receive times
  EXPECT_EQ(stats[1].dut_period_max_ns, (sent1_ns + 3'456'789) - (sent2_ns + 1'234'567));
}

TEST(RigLoop, SendTimesAndExecutionTimesAreReadFromTheInjectedClock) {
  RigLoopConfig cfg = no_wait();
  auto rig = make_rig(cfg);
  rig->plant.charge_steps_to(&rig->clock, 7'000);  // a plant step takes 7 µs of fake time ...
  rig->run_to(4);
  rig->plant.charge_steps_to(&rig->clock, 3'000);  // ... then 3 µs
  rig->run_to(11);
  // Sensor frames are stamped when sampled, after the step; not with the cycle's wake-up time.
  const auto sensors = rig->link.sent_of_type<SensorFrame>();
  ASSERT_EQ(sensors.size(), 2u);
  EXPECT_EQ(sensors[1].first, LoopRig::time_of(10) + 3'000);
  EXPECT_EQ(sensors[1].second.rig_time_ns, LoopRig::time_of(10) + 3'000);
  // Telemetry at cycles 1 and 11: the longest cycle since the previous sample (cycles 2..4).
  const auto samples = rig->take_telemetry();
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].exec_time_max_ns, 7'000);
  EXPECT_EQ(samples[1].rig_time_ns, LoopRig::time_of(11));
  EXPECT_EQ(samples[1].exec_time_max_ns, 7'000);
  // The answer's latency counts from the stamped send time.
  rig->link.deliver_at(LoopRig::time_of(15), answer(0, 1));
  rig->run_to(21);
  const auto later = rig->take_telemetry();
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0].exec_time_max_ns, 3'000);
  EXPECT_EQ(later[0].dut_latency_last_ns, LoopRig::time_of(15) - sensors[1].first);
}

TEST(RigLoop, SensorFramesAndTelemetryOnTheirDividersAndPhases) {
  RigLoopConfig cfg = no_wait();
  cfg.sensor_divider = 4;     // cycles 0, 4, 8, ...
  cfg.telemetry_divider = 5;  // cycles 1, 6, 11, ... (phase 1, away from the sensor frames)
  auto rig = make_rig(cfg);
  rig->run_to(21);
  const auto sensors = rig->link.sent_of_type<SensorFrame>();
  ASSERT_EQ(sensors.size(), 6u);
  for (uint32_t i = 0; i < sensors.size(); ++i) {
    const uint64_t cycle = 4 * i;
    EXPECT_EQ(sensors[i].first, LoopRig::time_of(cycle)) << i;
    EXPECT_EQ(sensors[i].second.seq, i);
    EXPECT_EQ(sensors[i].second.channel_count, 1u);
    EXPECT_EQ(sensors[i].second.counts[0], static_cast<int32_t>(cycle + 1));  // after the step
  }
  const auto samples = rig->take_telemetry();
  ASSERT_EQ(samples.size(), 5u);
  for (uint64_t i = 0; i < samples.size(); ++i) {
    const uint64_t cycle = 1 + 5 * i;
    EXPECT_EQ(samples[i].seq, i);
    EXPECT_EQ(samples[i].rig_time_ns, LoopRig::time_of(cycle)) << i;
    EXPECT_EQ(samples[i].state[0], static_cast<double>(cycle + 1));
    EXPECT_FALSE(samples[i].end_of_run);
  }
  EXPECT_EQ(rig->loop.results().sensor_frames, 6u);
  EXPECT_EQ(rig->loop.results().telemetry_pushed, 5u);

  // A divider of 1 runs every cycle from cycle 0.
  RigLoopConfig every = no_wait();
  every.telemetry_divider = 1;
  auto rig1 = make_rig(every);
  rig1->run_to(2);
  const auto all = rig1->take_telemetry();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].rig_time_ns, LoopRig::time_of(0));
  EXPECT_EQ(all[2].rig_time_ns, LoopRig::time_of(2));
}

TEST(RigLoop, HeartbeatEvery100msWithUptimeFromTheStart) {
  auto rig = make_rig(no_wait());  // 10 kHz: every 1000 cycles, phase 2
  rig->run_to(3002);
  const auto beats = rig->link.sent_of_type<Heartbeat>();
  ASSERT_EQ(beats.size(), 4u);
  for (uint32_t i = 0; i < beats.size(); ++i) {
    const uint64_t cycle = 2 + 1000 * i;
    EXPECT_EQ(beats[i].first, LoopRig::time_of(cycle)) << i;
    EXPECT_EQ(beats[i].second.seq, i);
    EXPECT_EQ(beats[i].second.role, hil::link::Role::kRig);
    // (cycle + 1) periods since on_start, in whole ms: 0, 100, 200, 300.
    EXPECT_EQ(beats[i].second.uptime_ms, 100 * i);
  }
  EXPECT_GT(rig->clock.reads(), 0u);  // the loop took its own times from the injected clock
}

TEST(RigLoop, MaxPlantStepsFinishesAtTheExactStep) {
  RigLoopConfig cfg = no_wait();
  cfg.max_plant_steps = 25;
  auto rig = make_rig(cfg);
  rig->run_to(23);
  EXPECT_EQ(rig->plant.steps(), 24u);
  EXPECT_FALSE(rig->loop.finished());
  rig->run_to(24);
  EXPECT_EQ(rig->plant.steps(), 25u);
  EXPECT_TRUE(rig->loop.finished());
  rig->run_to(40);
  EXPECT_EQ(rig->plant.steps(), 25u);
  EXPECT_EQ(rig->loop.results().plant_steps, 25u);
  EXPECT_EQ(rig->link.sent_of_type<SensorFrame>().size(), 5u);  // the DUT still gets frames
}

TEST(RigLoop, LinkDownAndUpEventsAtTheCycleTheStateChanges) {
  RigLoopConfig cfg = no_wait();
  cfg.stats_period_ns = 1'000'000;  // link statistics at cycles 3, 13, 23
  auto rig = make_rig(cfg);
  rig->take_events();
  rig->run_to(4);
  rig->link.set_state(hil::link::LinkState::kDown);
  rig->link.mutable_stats().hangups = 1;
  rig->run_to(14);
  EXPECT_EQ(rig->take_events(), (std::vector<Event>{{Kind::kLinkDown, LoopRig::time_of(5), 0}}));
  rig->link.set_state(hil::link::LinkState::kUp);
  rig->run_to(23);
  EXPECT_EQ(rig->take_events(), (std::vector<Event>{{Kind::kLinkUp, LoopRig::time_of(15), 0}}));
  const auto stats = rig->take_link_stats();
  ASSERT_EQ(stats.size(), 3u);
  EXPECT_TRUE(stats[0].link_up);
  EXPECT_EQ(stats[0].interval_ns, LoopRig::time_of(3) - kStartNs);  // since on_start
  EXPECT_FALSE(stats[1].link_up);
  EXPECT_EQ(stats[1].hangups, 1u);
  EXPECT_EQ(stats[1].interval_ns, 10 * kPeriodNs);
  EXPECT_TRUE(stats[2].link_up);
  EXPECT_EQ(stats[2].frames_sent, rig->link.sent().size());
}

}  // namespace

namespace {

Heartbeat dut_heartbeat(hil::link::PlantId plant, uint32_t hash) {
  Heartbeat hb;
  hb.role = hil::link::Role::kDut;
  hb.plant_id = plant;
  hb.port_table_hash = hash;
  return hb;
}

RigLoopConfig rwp_rig() {
  RigLoopConfig cfg = no_wait();
  cfg.plant_id = hil::link::PlantId::kReactionWheelPendulum;
  cfg.port_table_hash = 0x1234abcdu;
  return cfg;
}

TEST(RigLoop, HeartbeatsDeclareTheRigsPlantAndPortTable) {
  auto rig = make_rig(rwp_rig());
  rig->run_to(2);
  const auto beats = rig->link.sent_of_type<Heartbeat>();
  ASSERT_EQ(beats.size(), 1u);
  EXPECT_EQ(beats[0].second.plant_id, hil::link::PlantId::kReactionWheelPendulum);
  EXPECT_EQ(beats[0].second.port_table_hash, 0x1234abcdu);
}

// A DUT whose heartbeat declares another plant is refused from that heartbeat on: one event
// naming what it declared, its actuator frames neither applied nor counted, the plant not started
// by them; a heartbeat that declares the right plant (a reflashed DUT) lifts the refusal.
TEST(RigLoop, DutDeclaringAnotherPlantIsRefusedWithOneEventUntilItDeclaresThisOne) {
  RigLoopConfig cfg = rwp_rig();
  cfg.wait_for_dut_ns = 1'000'000'000;  // the plant waits for an accepted answer
  auto rig = make_rig(cfg);
  const int64_t hb_ns = LoopRig::time_of(5);
  rig->link.deliver_at(hb_ns, dut_heartbeat(hil::link::PlantId::kCartPendulum, 0x55aa55aau));
  rig->link.deliver_at(LoopRig::time_of(11), answer(0, 1, 0.5));
  rig->link.deliver_at(LoopRig::time_of(21), dut_heartbeat(hil::link::PlantId::kCartPendulum,
                                                           0x55aa55aau));  // still wrong: no event
  rig->link.deliver_at(LoopRig::time_of(25), answer(1, 2, 0.5));
  rig->run_to(30);
  const int64_t declared = (int64_t{2} << 32) | 0x55aa55aa;
  EXPECT_EQ(rig->take_events(), (std::vector<Event>{{Kind::kDutWrongPlant, hb_ns, declared}}));
  const auto& r = rig->loop.results();
  EXPECT_EQ(r.refused_actuator_frames, 2u);
  EXPECT_EQ(r.actuator_frames, 0u);
  EXPECT_EQ(r.dut_plant_id, 2u);
  EXPECT_EQ(r.dut_port_table_hash, 0x55aa55aau);
  EXPECT_FALSE(rig->loop.plant_started());
  EXPECT_EQ(rig->plant.steps(), 0u);

  // Reflashed: the right plant and table.
  rig->link.deliver_at(LoopRig::time_of(40), dut_heartbeat(cfg.plant_id, cfg.port_table_hash));
  rig->link.deliver_at(LoopRig::time_of(45), answer(2, 4, 0.25));
  rig->run_to(50);
  EXPECT_EQ(rig->take_events(),
            (std::vector<Event>{{Kind::kDutFirstFrame, LoopRig::time_of(45), 0},
                                {Kind::kPlantStarted, LoopRig::time_of(45), 0}}));
  EXPECT_EQ(rig->loop.results().actuator_frames, 1u);
  EXPECT_EQ(rig->plant.last_step_duty(), wire(0.25));
}

TEST(RigLoop, DutWithTheRightPlantButAnotherPortTableIsRefused) {
  auto rig = make_rig(rwp_rig());
  rig->take_events();  // plant_started at on_start (no wait for the DUT)
  rig->link.deliver_at(LoopRig::time_of(3),
                       dut_heartbeat(hil::link::PlantId::kReactionWheelPendulum, 0x1234abceu));
  rig->link.deliver_at(LoopRig::time_of(4), answer(0, 0, 0.5));
  rig->run_to(10);
  const int64_t declared = (int64_t{1} << 32) | 0x1234abce;
  EXPECT_EQ(rig->take_events(),
            (std::vector<Event>{{Kind::kDutWrongPlant, LoopRig::time_of(3), declared}}));
  EXPECT_EQ(rig->loop.results().refused_actuator_frames, 1u);
  EXPECT_EQ(rig->plant.last_step_duty(), 0.0);  // the refused frame's 0.5 never reached it
}

// A DUT that declares nothing (plant id 0: an older firmware) is accepted.
TEST(RigLoop, DutDeclaringNoPlantIsAccepted) {
  auto rig = make_rig(rwp_rig());
  rig->link.deliver_at(LoopRig::time_of(3), dut_heartbeat(hil::link::PlantId::kUndeclared, 0));
  rig->link.deliver_at(LoopRig::time_of(4), answer(0, 0, 0.5));
  rig->run_to(10);
  EXPECT_EQ(rig->loop.results().refused_actuator_frames, 0u);
  EXPECT_EQ(rig->loop.results().actuator_frames, 1u);
  EXPECT_EQ(rig->loop.results().heartbeats_received, 1u);
}

// While the plant waits for a DUT that has not said anything yet, sensor frames go out every
// 100 ms instead of every 1 ms: a DUT that opens its port late (or is slow to start) does not
// find seconds of stale frames queued (issue 13: a 645-frame jump and tx_dropped were seen). From
// the DUT's first heartbeat on, full rate, while the plant still waits for its first answer.
TEST(RigLoop, UnheardDutGetsASensorFrameEvery100msAndFullRateFromItsFirstHeartbeat) {
  RigLoopConfig cfg;  // wait_for_dut 2 s, sensor frames every 10 cycles (1 kHz)
  auto rig = make_rig(cfg);
  rig->run_to(2999);
  const auto waiting = rig->link.sent_of_type<SensorFrame>();
  ASSERT_EQ(waiting.size(), 3u);  // cycles 0, 1000, 2000
  EXPECT_EQ(waiting[1].first - waiting[0].first, 100'000'000);
  EXPECT_EQ(waiting[2].first - waiting[1].first, 100'000'000);
  rig->link.deliver_at(LoopRig::time_of(3000) - 1'000,
                       dut_heartbeat(hil::link::PlantId::kUndeclared, 0));
  rig->run_to(3100);
  EXPECT_EQ(rig->link.sent_of_type<SensorFrame>().size(), 3u + 11u);  // 3000, 3010, .., 3100
  EXPECT_FALSE(rig->loop.plant_started());
  EXPECT_EQ(rig->plant.steps(), 0u);
  // The DUT going silent later does not throttle again: only an unheard DUT is.
  rig->run_to(4100);
  EXPECT_EQ(rig->link.sent_of_type<SensorFrame>().size(), 3u + 111u);
}

}  // namespace

// Who is on the link (docs/protocol.md, heartbeat; issue 15). Cycles are 100 us: a heartbeat
// every 1000 cycles is one every 100 ms.
namespace {

Heartbeat beat(hil::link::Role role, uint32_t uptime_ms) {
  Heartbeat hb;
  hb.role = role;
  hb.uptime_ms = uptime_ms;
  return hb;
}
constexpr auto kDutRole = hil::link::Role::kDut;
int64_t packed(uint32_t hi, uint32_t lo) {
  return static_cast<int64_t>((uint64_t{hi} << 32) | lo);
}

// The rig's own role coming back: one event per episode (a new one after 1 s without), counted
// apart from the DUT's heartbeats, and the rig's own sensor frames counted as received.
TEST(RigLoop, HeartbeatsWithTheRigsRoleAreALoopedBackLinkOneEventPerEpisode) {
  auto rig = make_rig(no_wait());
  rig->take_events();
  for (uint64_t c : {1000u, 2000u, 3000u}) {
    rig->link.deliver_at(LoopRig::time_of(c), beat(hil::link::Role::kRig, 40 + c / 10));
  }
  rig->link.deliver_at(LoopRig::time_of(3001), SensorFrame{});
  rig->link.deliver_at(LoopRig::time_of(14001), beat(hil::link::Role::kRig, 1440));  // 1.1 s later
  rig->run_to(15000);
  EXPECT_EQ(rig->take_events(),
            (std::vector<Event>{{Kind::kLinkLoopedBack, LoopRig::time_of(1000), 140'000'000},
                                {Kind::kLinkLoopedBack, LoopRig::time_of(14001), 1'440'000'000}}));
  const auto& r = rig->loop.results();
  EXPECT_EQ(r.own_role_heartbeats, 4u);
  EXPECT_EQ(r.heartbeats_received, 0u);
  EXPECT_EQ(r.sensor_frames_received, 1u);
  EXPECT_EQ(r.dut_uptime_sequences, 0u);
}

// Uptime going backwards and the old sequence not going on: one dut_restarted, judged at the new
// sequence's second heartbeat; value: where the old one was expected, the new one's first uptime.
TEST(RigLoop, DutUptimeGoingBackwardsForGoodIsOneRestart) {
  auto rig = make_rig(no_wait());
  rig->take_events();
  for (uint32_t k = 1; k <= 3; ++k) {
    rig->link.deliver_at(LoopRig::time_of(1000 * k), beat(kDutRole, 100 * k));
  }
  rig->link.deliver_at(LoopRig::time_of(5000), beat(kDutRole, 50));  // 200 ms after uptime 300
  rig->link.deliver_at(LoopRig::time_of(6000), beat(kDutRole, 150));
  rig->link.deliver_at(LoopRig::time_of(7000), beat(kDutRole, 250));
  rig->run_to(8000);
  EXPECT_EQ(rig->take_events(),
            (std::vector<Event>{{Kind::kDutRestarted, LoopRig::time_of(6000), packed(500, 50)}}));
  EXPECT_EQ(rig->loop.results().dut_uptime_sequences, 2u);
  EXPECT_EQ(rig->loop.results().heartbeats_received, 6u);
}

// A DUT that was stopped for 0.5 s keeps its uptime sequence (its clock ran on): nothing raised.
TEST(RigLoop, DutStoppedForAWhileIsNeitherRestartedNorASecondPeer) {
  auto rig = make_rig(no_wait());
  rig->take_events();
  rig->link.deliver_at(LoopRig::time_of(1000), beat(kDutRole, 1000));
  rig->link.deliver_at(LoopRig::time_of(2000), beat(kDutRole, 1100));
  rig->link.deliver_at(LoopRig::time_of(7000), beat(kDutRole, 1600));
  rig->link.deliver_at(LoopRig::time_of(7001), beat(kDutRole, 1600));  // a catch-up burst
  rig->link.deliver_at(LoopRig::time_of(8000), beat(kDutRole, 1700));
  rig->run_to(9000);
  EXPECT_TRUE(rig->take_events().empty());
  EXPECT_EQ(rig->loop.results().dut_uptime_sequences, 1u);
}

// Two DUTs on one link: two interleaved uptime sequences. One dut_second_peer (at the first
// heartbeat of the older one after the newer one appeared), no restart.
TEST(RigLoop, TwoInterleavedDutUptimeSequencesAreOneSecondPeer) {
  auto rig = make_rig(no_wait());
  rig->take_events();
  for (uint32_t k = 1; k <= 6; ++k) {
    rig->link.deliver_at(LoopRig::time_of(1000 * k), beat(kDutRole, 5000 + 100 * k));
    rig->link.deliver_at(LoopRig::time_of(1000 * k + 500), beat(kDutRole, 200 + 100 * k));
  }
  rig->run_to(7000);
  EXPECT_EQ(
      rig->take_events(),
      (std::vector<Event>{{Kind::kDutSecondPeer, LoopRig::time_of(2000), packed(350, 5200)}}));
  EXPECT_EQ(rig->loop.results().dut_uptime_sequences, 2u);
}

}  // namespace
