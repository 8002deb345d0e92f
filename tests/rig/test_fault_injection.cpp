// Each rig-side fault kind changes what the DUT sees (or what the plant receives) exactly as
// docs/scenarios.md specifies: a sensor code, a duty, a frame, bit for bit, on a fake link.
#include <gtest/gtest.h>

#include <algorithm>

#include <array>
#include <cmath>
#include <limits>
#include <variant>
#include <vector>

#include "fake_clock.hpp"
#include "fake_dut_link.hpp"
#include "hil/link/frame_codec.hpp"
#include "hil/rig/fault_timeline.hpp"
#include "hil/rig/faulty_link.hpp"

namespace {

using hil::rig::FaultEvent;
using hil::rig::FaultKind;
using hil::rig::FaultTimeline;
using hil::rig::LinkDirection;

FaultEvent event(FaultKind kind, int64_t start, int64_t end, double value, int channel = 0) {
  FaultEvent e;
  e.kind = kind;
  e.start_step = start;
  e.end_step = end;
  e.channel = channel;
  e.has_value = true;
  e.value = value;
  return e;
}

// Channel 0's code at steps 0..n-1 when the plant reads `code_at(step)` and one event applies;
// channel 1 must never change.
template <class CodeAt>
std::vector<int32_t> sensor_run(FaultTimeline& t, int n, CodeAt code_at) {
  std::vector<int32_t> out;
  for (int k = 0; k < n; ++k) {
    std::array<int32_t, 2> codes = {code_at(k), 777};
    t.apply_sensors(k, k * 0.001, codes);
    EXPECT_EQ(codes[1], 777) << "step " << k;
    out.push_back(codes[0]);
  }
  return out;
}

const auto ramp = [](int k) { return 100 + 10 * k; };

TEST(SensorFaults, StuckHoldsTheCodeAtTheStartOrTheGivenValue) {
  FaultEvent e = event(FaultKind::kSensorStuck, 2, 4, 0);
  e.has_value = false;
  FaultTimeline held(std::vector<FaultEvent>{e}, 1);
  EXPECT_EQ(sensor_run(held, 6, ramp), (std::vector<int32_t>{100, 110, 120, 120, 140, 150}));
  FaultTimeline given(std::vector<FaultEvent>{event(FaultKind::kSensorStuck, 2, 4, -5)}, 1);
  EXPECT_EQ(sensor_run(given, 6, ramp), (std::vector<int32_t>{100, 110, -5, -5, 140, 150}));
}

TEST(SensorFaults, OffsetGainDropoutSaturationInTheirWindowOnly) {
  FaultTimeline off(std::vector<FaultEvent>{event(FaultKind::kSensorOffset, 1, 3, 40)}, 1);
  EXPECT_EQ(sensor_run(off, 4, ramp), (std::vector<int32_t>{100, 150, 160, 130}));
  FaultTimeline gain(std::vector<FaultEvent>{event(FaultKind::kSensorGain, 1, 3, 0.5)}, 1);
  EXPECT_EQ(sensor_run(gain, 4, ramp), (std::vector<int32_t>{100, 55, 60, 130}));
  FaultTimeline drop(std::vector<FaultEvent>{event(FaultKind::kSensorDropout, 1, 3, 0)}, 1);
  EXPECT_EQ(sensor_run(drop, 4, ramp), (std::vector<int32_t>{100, 0, 0, 130}));
  FaultTimeline sat(std::vector<FaultEvent>{event(FaultKind::kSensorSaturation, 0, 4, 115)}, 1);
  EXPECT_EQ(sensor_run(sat, 4, ramp), (std::vector<int32_t>{100, 110, 115, 115}));
}

TEST(SensorFaults, SpikeIsOneFrameAndLostCountsStayLost) {
  FaultEvent spike = event(FaultKind::kSensorSpike, 2, 3, 1000);
  FaultTimeline s(std::vector<FaultEvent>{spike}, 1);
  EXPECT_EQ(sensor_run(s, 5, ramp), (std::vector<int32_t>{100, 110, 1120, 130, 140}));
  FaultTimeline lost(std::vector<FaultEvent>{event(FaultKind::kEncoderLostCounts, 1, 2, 7)}, 1);
  EXPECT_EQ(sensor_run(lost, 4, ramp), (std::vector<int32_t>{100, 103, 113, 123}));
}

TEST(SensorFaults, BiasDriftGrowsWithPlantTime) {
  // 1000 counts/s from step 1 (t = 1 ms): +0, +1, +2 counts.
  FaultTimeline d(std::vector<FaultEvent>{event(FaultKind::kSensorBiasDrift, 1, 10, 1000)}, 1);
  EXPECT_EQ(sensor_run(d, 4, [](int) { return 0; }), (std::vector<int32_t>{0, 0, 1, 2}));
}

TEST(SensorFaults, NoiseIsReproducibleFromTheSeedAndHasTheAskedSigma) {
  const auto run = [](uint64_t seed) {
    FaultTimeline t(std::vector<FaultEvent>{event(FaultKind::kSensorNoise, 0, 100000, 20)}, seed);
    return sensor_run(t, 20000, [](int) { return 0; });
  };
  const auto a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double sum = 0, sum2 = 0;
  for (const int32_t v : a) {
    sum += v;
    sum2 += static_cast<double>(v) * v;
  }
  const double mean = sum / a.size(), sigma = std::sqrt(sum2 / a.size() - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.6);    // 4 standard errors of 20 / sqrt(20000)
  EXPECT_NEAR(sigma, 20.0, 0.5);  // rounding adds 1/12 count^2
}

std::vector<double> duty_run(FaultTimeline& t, int n, double (*duty_at)(int)) {
  std::vector<double> out;
  for (int k = 0; k < n; ++k) {
    std::array<double, 2> d = {duty_at(k), 0.25};
    t.apply_actuators(k, d);
    out.push_back(d[0]);
  }
  return out;
}
double duty_ramp(int k) {
  return -0.6 + 0.2 * k;  // -0.6, -0.4, -0.2, 0, 0.2, 0.4
}

TEST(ActuatorFaults, ClampDeadZoneStuckInvertedDisconnected) {
  const auto near = [](std::vector<double> got, std::vector<double> want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-15) << i;
  };
  FaultTimeline clamp(std::vector<FaultEvent>{event(FaultKind::kDutyClamp, 0, 6, 0.3)}, 1);
  near(duty_run(clamp, 6, duty_ramp), {-0.3, -0.3, -0.2, 0, 0.2, 0.3});
  FaultTimeline dz(std::vector<FaultEvent>{event(FaultKind::kDutyDeadZone, 0, 6, 0.3)}, 1);
  near(duty_run(dz, 6, duty_ramp), {-0.6, -0.4, 0, 0, 0, 0.4});
  FaultEvent stuck = event(FaultKind::kDutyStuck, 1, 4, 0);
  stuck.has_value = false;
  FaultTimeline st(std::vector<FaultEvent>{stuck}, 1);
  near(duty_run(st, 6, duty_ramp), {-0.6, -0.4, -0.4, -0.4, 0.2, 0.4});
  FaultTimeline inv(std::vector<FaultEvent>{event(FaultKind::kDutyInverted, 2, 4, 0)}, 1);
  near(duty_run(inv, 6, duty_ramp), {-0.6, -0.4, 0.2, 0, 0.2, 0.4});
  FaultTimeline off(std::vector<FaultEvent>{event(FaultKind::kMotorDisconnected, 0, 2, 0)}, 1);
  near(duty_run(off, 3, duty_ramp), {0, 0, -0.2});
}

// The PRBS from its definition, written independently of prbs15_next: the bit sequence
// b[n] = b[n-15] xor b[n-14] from the event's start state (the spec: (seed + 0x9E37 (i + 1)) &
// 0x7FFF | 1 for the i-th event, oldest bit first), one new bit per hold.
std::vector<int> prbs_bits(uint64_t seed, std::size_t event_index, std::size_t count) {
  const auto state = static_cast<unsigned>(((seed + 0x9E37u * (event_index + 1)) & 0x7FFFu) | 1u);
  std::vector<int> b;
  for (int j = 14; j >= 0; --j) b.push_back(static_cast<int>((state >> j) & 1u));
  std::vector<int> out;
  for (std::size_t n = 0; n < count; ++n) {
    b.push_back(b[b.size() - 15] ^ b[b.size() - 14]);
    out.push_back(b.back());
  }
  return out;
}

TEST(ActuatorFaults, PrbsAddsAHeldMaximalLengthSequence) {
  FaultEvent e = event(FaultKind::kDutyPrbs, 5, 5 + 3 * 40, 0.1);
  e.count = 3;  // each bit held 3 plant steps
  FaultTimeline t(std::vector<FaultEvent>{event(FaultKind::kDutyClamp, 0, 1, 1.0), e}, 42);
  const auto got = duty_run(t, 5 + 3 * 40 + 4, duty_ramp);
  const auto bits = prbs_bits(42, 1, 40);
  for (int k = 0; k < static_cast<int>(got.size()); ++k) {
    const bool on = k >= 5 && k < 5 + 3 * 40;
    const double want =
        std::clamp(duty_ramp(k), k < 1 ? -1.0 : -1e9, k < 1 ? 1.0 : 1e9) +
        (on ? (bits[static_cast<std::size_t>((k - 5) / 3)] != 0 ? 0.1 : -0.1) : 0.0);
    EXPECT_NEAR(got[static_cast<std::size_t>(k)], want, 1e-12) << "step " << k;
  }
  // Maximal length: the LFSR's period is 2^15 - 1 with one more 1 than 0s in a period.
  uint16_t s = 1;
  int ones = 0, period = 0;
  do {
    s = hil::rig::prbs15_next(s);
    ones += s & 1u;
    ++period;
  } while (s != 1 && period < 70000);
  EXPECT_EQ(period, 32767);
  EXPECT_EQ(ones, 16384);
  // Two runs with the same seed see the same excitation; another seed another.
  FaultTimeline again(std::vector<FaultEvent>{event(FaultKind::kDutyClamp, 0, 1, 1.0), e}, 42);
  EXPECT_EQ(duty_run(again, static_cast<int>(got.size()), duty_ramp), got);
  FaultTimeline other(std::vector<FaultEvent>{event(FaultKind::kDutyClamp, 0, 1, 1.0), e}, 7);
  EXPECT_NE(duty_run(other, static_cast<int>(got.size()), duty_ramp), got);
}

TEST(ActuatorFaults, ChannelSelectsOneActuatorAndMinusOneAll) {
  FaultTimeline one(std::vector<FaultEvent>{event(FaultKind::kDutyInverted, 0, 9, 0, 1)}, 1);
  std::array<double, 2> d = {0.5, 0.25};
  one.apply_actuators(0, d);
  EXPECT_EQ(d, (std::array<double, 2>{0.5, -0.25}));
  FaultTimeline all(std::vector<FaultEvent>{event(FaultKind::kDutyInverted, 0, 9, 0, -1)}, 1);
  d = {0.5, 0.25};
  all.apply_actuators(0, d);
  EXPECT_EQ(d, (std::array<double, 2>{-0.5, -0.25}));
}

TEST(ActuatorFaults, DelayGivesTheDutyOfNStepsAgo) {
  FaultEvent e = event(FaultKind::kDutyDelay, 3, 100, 0);
  e.count = 2;
  FaultTimeline t(std::vector<FaultEvent>{e}, 1);
  const auto got = duty_run(t, 7, duty_ramp);
  // Steps 3.. receive the duty of step k-2.
  const std::vector<double> want = {duty_ramp(0), duty_ramp(1), duty_ramp(2), duty_ramp(1),
                                    duty_ramp(2), duty_ramp(3), duty_ramp(4)};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_DOUBLE_EQ(got[i], want[i]) << i;
}

// Loads (disturbances): the sum of the active events on each load, 0 outside them; a timeline
// without a load event writes nothing (the plant's loads are left alone).
TEST(LoadEvents, StepsAndImpulsesAddOnTheirLoadInTheirWindowOnly) {
  FaultTimeline none(std::vector<FaultEvent>{event(FaultKind::kDutyInverted, 0, 9, 0)}, 1);
  std::array<double, 2> loads = {7, 7};
  EXPECT_FALSE(none.apply_loads(0, loads));
  EXPECT_EQ(loads, (std::array<double, 2>{7, 7}));
  FaultTimeline t(std::vector<FaultEvent>{event(FaultKind::kLoadStep, 2, 6, 0.5, 0),
                                          event(FaultKind::kLoadImpulse, 4, 5, 20.0, 0),
                                          event(FaultKind::kLoadStep, 0, 3, -1.0, 1)},
                  1);
  std::vector<std::array<double, 2>> got;
  for (int64_t k = 0; k < 7; ++k) {
    EXPECT_TRUE(t.apply_loads(k, loads));
    got.push_back(loads);
  }
  const std::vector<std::array<double, 2>> want = {{0, -1},   {0, -1},  {0.5, -1}, {0.5, 0},
                                                   {20.5, 0}, {0.5, 0}, {0, 0}};
  EXPECT_EQ(got, want);
}

// A parameter is the value of its last active change, NaN (the preset's) outside every change.
TEST(ParameterEvents, TheLastActiveChangeWinsAndNaNOutside) {
  FaultTimeline none(std::vector<FaultEvent>{event(FaultKind::kLoadStep, 0, 9, 1.0, 0)}, 1);
  std::array<double, 2> values = {7, 7};
  EXPECT_FALSE(none.apply_parameters(0, values));
  EXPECT_EQ(values, (std::array<double, 2>{7, 7}));
  FaultTimeline t(std::vector<FaultEvent>{event(FaultKind::kParameterChange, 1, 5, 20.0, 0),
                                          event(FaultKind::kParameterChange, 3, 4, 12.0, 0),
                                          event(FaultKind::kParameterChange, 2, 3, 0.5, 1)},
                  1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::array<double, 2>> want = {{nan, nan}, {20, nan}, {20, 0.5},
                                                   {12, nan},  {20, nan}, {nan, nan}};
  for (int64_t k = 0; k < 6; ++k) {
    ASSERT_TRUE(t.apply_parameters(k, values));
    for (std::size_t c = 0; c < 2; ++c) {
      const double w = want[static_cast<std::size_t>(k)][c];
      if (std::isnan(w)) {
        EXPECT_TRUE(std::isnan(values[c])) << "step " << k << " channel " << c;
      } else {
        EXPECT_EQ(values[c], w) << "step " << k << " channel " << c;
      }
    }
  }
}

TEST(FaultTimelineSetup, RefusesWhatDoesNotFitTheStorage) {
  std::vector<FaultEvent> many(FaultTimeline::kMaxEvents + 1,
                               event(FaultKind::kSensorOffset, 0, 1, 1));
  EXPECT_THROW(FaultTimeline(many, 1), std::invalid_argument);
  FaultEvent d = event(FaultKind::kDutyDelay, 0, 1, 0);
  d.count = FaultTimeline::kMaxDelayCycles;
  EXPECT_THROW(FaultTimeline(std::vector<FaultEvent>{d}, 1), std::invalid_argument);
  EXPECT_THROW(
      FaultTimeline(std::vector<FaultEvent>{event(FaultKind::kSensorOffset, 0, 1, 1, 12)}, 1),
      std::invalid_argument);
}

// ---- link faults on a fake link

hil::link::Frame sensor_frame(uint32_t seq) {
  hil::link::SensorFrame s;
  s.seq = seq;
  s.channel_count = 1;
  s.counts[0] = static_cast<int32_t>(seq);
  return s;
}
hil::link::Frame actuator_frame(uint32_t seq) {
  hil::link::ActuatorFrame a;
  a.dut_seq = seq;
  a.channel_count = 1;
  return a;
}

struct Collect final : hil::link::FrameHandler {
  std::vector<std::pair<uint32_t, int64_t>> got;  // dut_seq, rx time
  void on_frame(const hil::link::Frame& f, int64_t t) noexcept override {
    got.emplace_back(std::get<hil::link::ActuatorFrame>(f).dut_seq, t);
  }
};

struct LinkRig {
  hil::test::FakeClock clock;
  hil::test::FakeDutLink inner{clock};
  FaultTimeline timeline;
  std::unique_ptr<hil::rig::FaultyLink> link;
  explicit LinkRig(std::vector<FaultEvent> events) : timeline(events, 3) {
    link = std::make_unique<hil::rig::FaultyLink>(inner, timeline);
  }
  // Sends frames 0..n-1 to the DUT, one per step (1 ms), and returns the seqs that went out.
  std::vector<uint32_t> send_steps(int n) {
    for (int k = 0; k < n; ++k) {
      clock.set_ns(k * 1'000'000);
      link->set_step(k, clock.now_ns());
      link->send(sensor_frame(static_cast<uint32_t>(k)));
    }
    std::vector<uint32_t> seqs;
    for (const auto& [t, f] : inner.sent_of_type<hil::link::SensorFrame>()) seqs.push_back(f.seq);
    return seqs;
  }
};

FaultEvent link_event(FaultKind kind, int64_t start, int64_t end,
                      LinkDirection dir = LinkDirection::kBoth) {
  FaultEvent e = event(kind, start, end, 0);
  e.direction = dir;
  return e;
}

TEST(LinkFaults, DropKOfNInEachBlockOfTheWindow) {
  FaultEvent e = link_event(FaultKind::kLinkDrop, 2, 8, LinkDirection::kToDut);
  e.count = 2;
  e.of = 3;
  LinkRig r({e});
  EXPECT_EQ(r.send_steps(10), (std::vector<uint32_t>{0, 1, 4, 7, 8, 9}));
  EXPECT_EQ(r.link->injected().dropped_to_dut, 4u);
}

TEST(LinkFaults, DuplicateAndReorder) {
  LinkRig dup({link_event(FaultKind::kLinkDuplicate, 1, 3)});
  EXPECT_EQ(dup.send_steps(4), (std::vector<uint32_t>{0, 1, 1, 2, 2, 3}));
  LinkRig re({link_event(FaultKind::kLinkReorder, 1, 5)});
  EXPECT_EQ(re.send_steps(6), (std::vector<uint32_t>{0, 2, 1, 4, 3, 5}));
  // A window that closes on a held frame lets it out at the next step, late rather than lost.
  LinkRig odd({link_event(FaultKind::kLinkReorder, 1, 4)});
  EXPECT_EQ(odd.send_steps(6), (std::vector<uint32_t>{0, 2, 1, 3, 4, 5}));
}

TEST(LinkFaults, DelayHoldsFramesForTheTimeInOrder) {
  FaultEvent e = link_event(FaultKind::kLinkDelay, 0, 3, LinkDirection::kToDut);
  e.delay_ns = 2'500'000;
  LinkRig r({e});
  r.send_steps(8);
  const auto sent = r.inner.sent_of_type<hil::link::SensorFrame>();
  ASSERT_EQ(sent.size(), 8u);
  // Frames 0..2 held 2.5 ms: out at the first step at or after 2.5, 3.5, 4.5 ms; frames 3, 4
  // queue behind them (order kept), then the line is clear.
  const std::vector<std::pair<uint32_t, int64_t>> want = {
      {0, 3'000'000}, {1, 4'000'000}, {2, 5'000'000}, {3, 5'000'000},
      {4, 5'000'000}, {5, 5'000'000}, {6, 6'000'000}, {7, 7'000'000}};
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(sent[i].second.seq, want[i].first) << i;
    EXPECT_EQ(sent[i].first, want[i].second) << i;
  }
}

TEST(LinkFaults, DownDiscardsBothWaysAndDelayFromTheDutMakesAnswersLate) {
  LinkRig r({link_event(FaultKind::kLinkDown, 1, 3)});
  EXPECT_EQ(r.send_steps(4), (std::vector<uint32_t>{0, 3}));
  FaultEvent d = link_event(FaultKind::kLinkDelay, 0, 100, LinkDirection::kFromDut);
  d.delay_ns = 2'000'000;
  LinkRig late({d, link_event(FaultKind::kLinkDown, 5, 6, LinkDirection::kFromDut)});
  Collect c;
  late.inner.deliver_at(0, actuator_frame(1));
  late.inner.deliver_at(3'000'000, actuator_frame(3));  // due at 5 ms, in the outage: lost
  late.inner.deliver_at(5'000'000, actuator_frame(2));  // due at 7 ms, after the outage
  for (int k = 0; k < 9; ++k) {
    late.clock.set_ns(k * 1'000'000);
    late.link->set_step(k, late.clock.now_ns());
    late.link->receive(c);
  }
  ASSERT_EQ(c.got.size(), 2u);
  EXPECT_EQ(c.got[0], (std::pair<uint32_t, int64_t>{1, 2'000'000}));
  EXPECT_EQ(c.got[1], (std::pair<uint32_t, int64_t>{2, 7'000'000}));
  EXPECT_EQ(late.link->injected().down_from_dut, 1u);
}

// Counts the LinkCut calls with the step they came in.
struct RecordingCut final : hil::rig::LinkCut {
  std::vector<std::pair<char, int64_t>> calls;
  int64_t step = 0;
  void cut() noexcept override { calls.emplace_back('c', step); }
  void restore() noexcept override { calls.emplace_back('r', step); }
};

TEST(LinkFaults, AHangUpCutsTheRealLinkOnItsFirstStepAndRestoresItAfterItsLast) {
  FaultEvent hang = link_event(FaultKind::kLinkDown, 2, 5);
  hang.hang_up = true;
  const FaultEvent plain = link_event(FaultKind::kLinkDown, 7, 9);  // frames only: no cut
  LinkRig r({hang, plain});
  RecordingCut cut;
  r.link->attach_cut(&cut);
  for (int k = 0; k < 10; ++k) {
    cut.step = k;
    r.link->set_step(k, k * 1'000'000);
    r.link->send(sensor_frame(static_cast<uint32_t>(k)));
  }
  EXPECT_EQ(cut.calls, (std::vector<std::pair<char, int64_t>>{{'c', 2}, {'r', 5}}));
  EXPECT_EQ(r.link->injected().cuts, 1u);
  EXPECT_EQ(r.link->injected().down_to_dut, 5u);  // steps 2, 3, 4, 7, 8
}

TEST(LinkFaults, CorruptSendsTheFrameWithOneByteFlippedSoItsCrcFails) {
  FaultEvent e = link_event(FaultKind::kLinkCorrupt, 0, 4, LinkDirection::kToDut);
  e.count = 2;  // every 2nd frame
  LinkRig r({e});
  EXPECT_EQ(r.send_steps(4), (std::vector<uint32_t>{1, 3}));
  ASSERT_EQ(r.inner.raw().size(), 2u);
  hil::link::FrameDecoder decoder;
  int decoded = 0;
  for (const auto& bytes : r.inner.raw()) {
    std::array<uint8_t, hil::link::kMaxEncodedFrameSize> clean{};
    EXPECT_EQ(bytes.size(), hil::link::encode_frame(sensor_frame(0), clean));
    decoder.feed(bytes, [&](const hil::link::Frame&) { ++decoded; });
  }
  EXPECT_EQ(decoded, 0);
  EXPECT_EQ(decoder.stats().errors(), 2u);
}

TEST(LinkFaults, GarbageIsOneBurstOfTheAskedSizeAtTheStart) {
  FaultEvent e = link_event(FaultKind::kLinkGarbage, 2, 3);
  e.count = 600;
  LinkRig r({e});
  r.send_steps(5);
  std::size_t bytes = 0;
  for (const auto& chunk : r.inner.raw()) bytes += chunk.size();
  EXPECT_EQ(bytes, 600u);
  EXPECT_EQ(r.link->injected().garbage_bytes, 600u);
  EXPECT_EQ(r.inner.sent().size(), 5u);  // the frames themselves still go out
}

}  // namespace
