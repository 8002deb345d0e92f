// TelemetryPublisher -> TelemetrySubscriber in one process over Cyclone DDS with
// config/dds-loopback.xml: every field survives the IDL mapping.
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hil/monitor/dds_config.hpp"
#include "hil/monitor/telemetry_publisher.hpp"
#include "hil/monitor/telemetry_subscriber.hpp"

namespace hil::monitor {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

class TelemetryRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override { use_dds_config(HIL_DDS_LOOPBACK_CONFIG); }
  // Unique per process: other tests on this host may publish on the same domain at the same time.
  std::string rig_ = "roundtrip-" + std::to_string(::getpid());

  // Takes until `want` samples of rig_ arrived or the timeout passes.
  std::vector<ReceivedTelemetry> receive(TelemetrySubscriber& sub, std::size_t want) {
    std::vector<ReceivedTelemetry> got;
    std::vector<ReceivedTelemetry> batch(TelemetrySubscriber::kTakeBatch);
    const auto deadline = std::chrono::steady_clock::now() + seconds(10);
    while (got.size() < want && std::chrono::steady_clock::now() < deadline) {
      sub.wait_for_data(milliseconds(100));
      const std::size_t n = sub.take(batch);
      for (std::size_t i = 0; i < n; ++i) {
        if (batch[i].rig() == rig_) got.push_back(batch[i]);
      }
    }
    return got;
  }
};

TelemetrySample distinct_sample(uint64_t seq) {
  TelemetrySample s;
  s.seq = seq;
  s.rig_time_ns = 123'456'789'012 + static_cast<int64_t>(seq);
  s.sim_time_s = 1.25;
  s.state_count = 3;
  s.sensor_count = 2;
  s.actuator_count = 1;
  for (std::size_t i = 0; i < kMaxStates; ++i) s.state[i] = 0.5 + static_cast<double>(i);
  for (std::size_t i = 0; i < kMaxSensors; ++i) s.sensor_counts[i] = -100 - static_cast<int>(i);
  for (std::size_t i = 0; i < kMaxActuators; ++i) s.duty[i] = -0.25 * static_cast<double>(i + 1);
  s.wakeup_latency_max_ns = 41'000;
  s.wakeup_latency_last_ns = 12'000;
  s.exec_time_max_ns = 7'000;
  s.overruns_total = 3;
  s.cycles_total = 10'001;
  s.frames_sent = 9'999;
  s.frames_received = 9'998;
  s.frames_bad = 2;
  s.dut_latency_last_ns = 31'000;
  s.dut_alive = true;
  s.end_of_run = true;
  return s;
}

void expect_same(const TelemetrySample& a, const TelemetrySample& b) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.rig_time_ns, b.rig_time_ns);
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
  EXPECT_EQ(a.state_count, b.state_count);
  EXPECT_EQ(a.sensor_count, b.sensor_count);
  EXPECT_EQ(a.actuator_count, b.actuator_count);
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.sensor_counts, b.sensor_counts);
  EXPECT_EQ(a.duty, b.duty);
  EXPECT_EQ(a.wakeup_latency_max_ns, b.wakeup_latency_max_ns);
  EXPECT_EQ(a.wakeup_latency_last_ns, b.wakeup_latency_last_ns);
  EXPECT_EQ(a.exec_time_max_ns, b.exec_time_max_ns);
  EXPECT_EQ(a.overruns_total, b.overruns_total);
  EXPECT_EQ(a.cycles_total, b.cycles_total);
  EXPECT_EQ(a.frames_sent, b.frames_sent);
  EXPECT_EQ(a.frames_received, b.frames_received);
  EXPECT_EQ(a.frames_bad, b.frames_bad);
  EXPECT_EQ(a.dut_latency_last_ns, b.dut_latency_last_ns);
  EXPECT_EQ(a.dut_alive, b.dut_alive);
  EXPECT_EQ(a.end_of_run, b.end_of_run);
}

TEST_F(TelemetryRoundTrip, EveryFieldArrives) {
  TelemetrySubscriber sub;
  TelemetryPublisher pub(rig_);
  ASSERT_TRUE(pub.wait_for_reader(seconds(10)));
  ASSERT_TRUE(sub.wait_for_writer(seconds(10)));
  const TelemetrySample sent = distinct_sample(42);
  ASSERT_TRUE(pub.publish(sent));
  EXPECT_EQ(pub.published(), 1u);
  EXPECT_EQ(pub.errors(), 0u);
  EXPECT_STREQ(pub.last_error(), "");

  const std::vector<ReceivedTelemetry> got = receive(sub, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].rig(), rig_);
  expect_same(got[0].sample, sent);
  EXPECT_GT(got[0].receive_time_ns, 0);
}

// Every channel of a frame (link::kMaxChannels = 12 sensors, 12 actuators) and 8 states arrive:
// the two-wheeled robot's 8 sensors used to be cut to 4.
TEST_F(TelemetryRoundTrip, AllTwelveSensorsAndActuatorsArrive) {
  static_assert(kMaxSensors == 12 && kMaxActuators == 12 && kMaxStates == 8);
  TelemetrySubscriber sub;
  TelemetryPublisher pub(rig_);
  ASSERT_TRUE(pub.wait_for_reader(seconds(10)));
  ASSERT_TRUE(sub.wait_for_writer(seconds(10)));
  TelemetrySample sent = distinct_sample(7);
  sent.state_count = kMaxStates;
  sent.sensor_count = kMaxSensors;
  sent.actuator_count = kMaxActuators;
  ASSERT_TRUE(pub.publish(sent));
  const std::vector<ReceivedTelemetry> got = receive(sub, 1);
  ASSERT_EQ(got.size(), 1u);
  const TelemetrySample& r = got[0].sample;
  EXPECT_EQ(r.sensor_count, 12u);
  EXPECT_EQ(r.actuator_count, 12u);
  EXPECT_EQ(r.sensor_counts[11], -111);
  EXPECT_EQ(r.duty[11], -3.0);
  expect_same(r, sent);
}

TEST_F(TelemetryRoundTrip, ManySamplesInOrderAndStateOnlySamplesSkipped) {
  TelemetrySubscriber sub;
  constexpr uint64_t kCount = 600;  // more than one take batch
  {
    TelemetryPublisher pub(rig_);
    ASSERT_TRUE(pub.wait_for_reader(seconds(10)));
    ASSERT_TRUE(sub.wait_for_writer(seconds(10)));
    for (uint64_t i = 0; i < kCount; ++i) ASSERT_TRUE(pub.publish(distinct_sample(i)));
    ASSERT_TRUE(pub.wait_for_acks(seconds(10)));
    const std::vector<ReceivedTelemetry> got = receive(sub, kCount);
    ASSERT_EQ(got.size(), kCount);
    for (uint64_t i = 0; i < kCount; ++i) ASSERT_EQ(got[i].sample.seq, i);
  }
  // The publisher is gone: DDS delivers a state-only ("no writers") sample, which take skips.
  std::vector<ReceivedTelemetry> batch(8);
  bool woke = false;
  const auto deadline = std::chrono::steady_clock::now() + seconds(2);
  while (std::chrono::steady_clock::now() < deadline) {
    woke = sub.wait_for_data(milliseconds(100)) || woke;
    const std::size_t n = sub.take(batch);
    for (std::size_t i = 0; i < n; ++i) EXPECT_NE(batch[i].rig(), rig_) << "state-only sample";
  }
  EXPECT_TRUE(woke) << "no state-only sample arrived: this test no longer checks the skipping";
}

TEST_F(TelemetryRoundTrip, RigNameLengthIsChecked) {
  for (const std::string& bad : {std::string(), std::string(32, 'x')}) {
    try {
      TelemetryPublisher pub(bad);
      FAIL() << "accepted rig name of " << bad.size() << " characters";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("allowed 1..31"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(TelemetryPublisher(std::string(31, 'x')));
  EXPECT_THROW(TelemetryPublisher("*"), std::runtime_error);
}

TEST_F(TelemetryRoundTrip, BadDomainIdIsRejected) {
  try {
    TelemetrySubscriber sub(-1);
    FAIL() << "accepted domain -1";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("out of range 0..232"), std::string::npos) << e.what();
  }
}

TEST_F(TelemetryRoundTrip, WaitForReaderHonoursTheWatchedRig) {
  // Domain 7: nothing else on this host is expected to run an all-rigs reader there.
  constexpr int kDomain = 7;
  TelemetryPublisher pub(rig_, kDomain);
  {
    TelemetrySubscriber other(kDomain, "other-" + rig_);
    ASSERT_TRUE(other.wait_for_writer(seconds(10)));  // matched, but watches another rig
    EXPECT_FALSE(pub.wait_for_reader(milliseconds(300)));
    EXPECT_FALSE(pub.wait_for_reader(milliseconds(300), ReaderInterest::kThisRigOnly));
  }
  {
    TelemetrySubscriber all(kDomain);
    ASSERT_TRUE(all.wait_for_writer(seconds(10)));
    EXPECT_TRUE(pub.wait_for_reader(seconds(10)));
    EXPECT_FALSE(pub.wait_for_reader(milliseconds(300), ReaderInterest::kThisRigOnly));
  }
  TelemetrySubscriber mine(kDomain, rig_);
  EXPECT_TRUE(pub.wait_for_reader(seconds(10), ReaderInterest::kThisRigOnly));
}

TEST_F(TelemetryRoundTrip, WaitForReaderTimesOutWithoutReader) {
  // Domain 8: nothing on this host is expected to run a reader there.
  TelemetryPublisher pub("no-reader-" + std::to_string(::getpid()), 8);
  EXPECT_FALSE(pub.wait_for_reader(milliseconds(200)));
}

}  // namespace
}  // namespace hil::monitor
