// The loop thread must not touch the heap or take a lock after start-up. This runs the rig's real
// loop for 2 s with every feature on — RWP plant, pty link with a DUT answering on the far side
// (which goes silent and comes back, so the event paths run too), telemetry through the queue to
// DDS, events to spdlog, timing statistics — and counts every malloc/free/new/delete and every
// pthread mutex, rwlock, spinlock or semaphore operation made on the loop thread. A loop that takes
// no lock at all shares none with a non-RT thread.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>
#include <variant>

#include "alloc_counter.hpp"
#include "hil/link/frame_visit.hpp"
#include "hil/link/framed_link.hpp"
#include "hil/link/serial_port.hpp"
#include "hil/monitor/telemetry_publisher.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rig/rig_loop.hpp"
#include "hil/rig/rig_loop_wiring.hpp"
#include "hil/rig/scenario_run.hpp"
#include "hil/rig/telemetry_pump.hpp"
#include "hil/rt/clock.hpp"
#include "hil/rt/periodic_loop.hpp"
#include "lock_counter.hpp"

namespace {

// Starts counting once the wrapped task's start-up is over: everything after is the loop proper.
class CountingTask final : public hil::rt::CyclicTask {
 public:
  explicit CountingTask(hil::rt::CyclicTask& inner) : inner_(inner) {}
  void on_start() override {
    inner_.on_start();
    hil::test::start_counting_this_thread();
    hil::test::start_counting_locks_on_this_thread();
  }
  void on_cycle(const hil::rt::CycleInfo& info) noexcept override { inner_.on_cycle(info); }
  // The thread's own exit (std::thread frees its state) is not part of the loop.
  void on_stop() override {
    hil::test::stop_counting_locks_on_this_thread();
    hil::test::stop_counting_this_thread();
  }

 private:
  hil::rt::CyclicTask& inner_;
};

// A DUT on the pty slave: answers sensor frames at 200 Hz; silent between 0.8 s and 1.2 s.
void run_fake_dut(const std::string& tty, std::atomic<bool>& stop) {
  hil::link::FramedLink link(hil::link::SerialPort::open_device(tty, 115200));
  uint32_t last_seq = 0, dut_seq = 0;
  bool have = false;
  const int64_t start = hil::rt::monotonic_ns();
  int64_t next = start;
  while (!stop.load()) {
    link.poll([&](const hil::link::Frame& f) {
      hil::link::visit_frame(f, hil::link::Overloaded{
                                    [&](const hil::link::SensorFrame& s) {
                                      last_seq = s.seq;
                                      have = true;
                                    },
                                    [](const hil::link::ActuatorFrame&) {},
                                    [](const hil::link::Heartbeat&) {},
                                });
    });
    const double t = static_cast<double>(hil::rt::monotonic_ns() - start) * 1e-9;
    if (have && hil::rt::monotonic_ns() >= next && (t < 0.8 || t > 1.2)) {
      hil::link::ActuatorFrame a;
      a.dut_seq = dut_seq++;
      a.sensor_seq = last_seq;
      a.channel_count = 1;
      a.duty_q15[0] = hil::link::duty_to_q15(0.1);
      link.send(a);
      next += 5'000'000;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

// Every fault kind of a scenario, each active for 0.3 s somewhere in the 2 s run (two garbage
// bursts and a spike are instantaneous), and a criterion of every kind.
hil::rig::Scenario every_fault_kind(const hil::plant::Plant& plant) {
  hil::rig::Scenario s;
  s.file = "every-kind.toml";
  s.plant = "rwp";
  s.duration_s = 2.0;
  for (int k = 0; k < static_cast<int>(hil::rig::FaultKind::kCount); ++k) {
    hil::rig::ScenarioEvent e;
    e.kind = static_cast<hil::rig::FaultKind>(k);
    e.key = "event[" + std::to_string(k) + "]";
    e.at_s = 0.05 + 0.07 * k;
    const bool instant =
        e.kind == hil::rig::FaultKind::kLinkGarbage || e.kind == hil::rig::FaultKind::kSensorSpike;
    e.duration_s = instant ? -1 : 0.3;
    e.value = 3.0;
    if (hil::rig::is_sensor_fault(e.kind)) e.channel = std::string(plant.sensor_ports()[0].name);
    if (hil::rig::is_load_event(e.kind)) {
      e.channel = std::string(plant.disturbance_names()[0]);
      e.value = 0.01;  // N m (load_step) or N m s (load_impulse)
    }
    if (e.kind == hil::rig::FaultKind::kParameterChange) {
      e.channel = std::string(plant.parameters()[0].name);  // rwp: supply_V
      e.value = 20.0;
    }
    if (e.kind == hil::rig::FaultKind::kDutyClamp || e.kind == hil::rig::FaultKind::kDutyDeadZone ||
        e.kind == hil::rig::FaultKind::kDutyStuck)
      e.value = 0.2;
    e.count = e.kind == hil::rig::FaultKind::kLinkGarbage ? 300u : 3u;
    e.of = 5;
    e.delay_ms = 2.0;
    s.events.push_back(e);
  }
  for (int k = 0; k < static_cast<int>(hil::rig::CriterionKind::kCount); ++k) {
    hil::rig::CriterionSpec c;
    c.kind = static_cast<hil::rig::CriterionKind>(k);
    c.name = std::string(hil::rig::to_string(c.kind));
    c.limit = 1.0;
    c.from_s = 1.0;
    c.nominal_ms = 5.0;
    s.criteria.push_back(c);
  }
  return s;
}

TEST(RigLoop, NoHeapAllocationAndNoLockOnTheLoopThreadWithEveryFaultKindOn) {
  hil::test::reset_counted_allocations();
  hil::test::reset_counted_locks();
  hil::plant::RwpParams params;
  params.initial_state = {0.0872665, 0, 0, 0};
  hil::plant::ReactionWheelPendulum plant(params);
  hil::link::FramedLink link(hil::link::SerialPort::create_pty_master(115200));
  hil::rig::RigLoopConfig cfg;
  cfg.wait_for_dut_ns = 0;
  cfg.judged = hil::plant::find_plant("rwp").judged.value;
  const auto& judged = hil::plant::find_plant("rwp").judged;
  hil::rig::ScenarioRun scenario(every_fault_kind(plant), {}, plant, judged, link, true, 1e-4,
                                 20'000);
  hil::rig::RigLoopWiring wiring(cfg, plant, scenario.link());
  wiring.task().attach_scenario(scenario.hooks());
  auto pump = wiring.make_pump(nullptr);
  CountingTask counting(wiring.task());
  hil::rt::LoopConfig lc;
  lc.period_ns = 100'000;
  hil::rt::PeriodicLoop* loop = &wiring.make_loop(lc, counting);
  std::atomic<bool> stop_dut{false};
  pump->start();
  loop->start();
  std::thread dut([&] { run_fake_dut(link.port().path(), stop_dut); });
  std::this_thread::sleep_for(std::chrono::milliseconds(2200));
  loop->stop();
  stop_dut.store(true);
  dut.join();
  pump->stop();
  EXPECT_EQ(hil::test::counted_allocations(), 0u);
  if (hil::test::counts_locks()) {
    EXPECT_EQ(hil::test::counted_locks(), 0u);
  }
  // Every event started (the plant reached t = 2 s) and the faults did something.
  EXPECT_EQ(pump->events().count(hil::rig::RigEventKind::kFaultStart),
            static_cast<uint64_t>(hil::rig::FaultKind::kCount));
  EXPECT_GT(wiring.task().results().plant_steps, 17'000u);
  nlohmann::json report = {{"link", {{"frames_bad", 0}}}, {"loop", {{"overruns", 0}}}};
  scenario.add_to_report(report, wiring.task().results());
  EXPECT_GT(report["injected_link_faults"]["dropped_to_dut"].get<uint64_t>() +
                report["injected_link_faults"]["dropped_from_dut"].get<uint64_t>(),
            0u);
  EXPECT_EQ(report["injected_link_faults"]["garbage_bytes"].get<uint64_t>(), 300u);
  EXPECT_GT(report["injected_link_faults"]["corrupted"].get<uint64_t>(), 0u);
  EXPECT_EQ(report["criteria"].size(), static_cast<std::size_t>(hil::rig::CriterionKind::kCount));
  EXPECT_GT(report["trace"]["time_s"].size(), 1000u);
}

TEST(RigLoop, NoHeapAllocationAndNoLockOnTheLoopThreadWithEveryFeatureOn) {
  // The counter itself must work, or a 0 below proves nothing.
  hil::test::reset_counted_allocations();
  hil::test::start_counting_this_thread();
  // Called as functions (a new-expression may be elided by the compiler).
  void* volatile probe = ::operator new(16);
  ::operator delete(probe);
  hil::test::stop_counting_this_thread();
  ASSERT_EQ(hil::test::counted_allocations(), 2u);  // one new, one delete
  hil::test::reset_counted_allocations();
  if (hil::test::counts_locks()) {
    std::mutex probe_mutex;
    hil::test::start_counting_locks_on_this_thread();
    probe_mutex.lock();  // through libstdc++'s inline wrapper, as any library would
    probe_mutex.unlock();
    hil::test::stop_counting_locks_on_this_thread();
    ASSERT_EQ(hil::test::counted_locks(), 1u);
  }
  hil::test::reset_counted_locks();

  hil::plant::RwpParams params;
  params.initial_state = {0.0872665, 0, 0, 0};
  hil::plant::ReactionWheelPendulum plant(params);
  hil::link::FramedLink link(hil::link::SerialPort::create_pty_master(115200));

  hil::monitor::TelemetryPublisher::use_dds_config(HIL_SOURCE_DIR "/config/dds-loopback.xml");
  auto publisher = std::make_unique<hil::monitor::TelemetryPublisher>("alloc-test");
  hil::rig::RigLoopConfig cfg;
  cfg.wait_for_dut_ns = 0;
  cfg.dut_timeout_ns = 50'000'000;
  cfg.judged = hil::plant::find_plant("rwp").judged.value;  // judging runs on the loop thread too
  // The rig's own wiring: every queue (telemetry, events, RT log, timing, link statistics) is
  // attached and drained by the pump, as in hil-rig.
  hil::rig::RigLoopWiring wiring(cfg, plant, link);
  auto pump = wiring.make_pump(publisher.get());
  CountingTask counting(wiring.task());
  hil::rt::LoopConfig lc;
  lc.period_ns = 100'000;
  hil::rt::PeriodicLoop* loop = &wiring.make_loop(lc, counting);
  hil::rig::RigLoop* task = &wiring.task();

  std::atomic<bool> stop_dut{false};
  pump->start();
  loop->start();
  std::thread dut([&] { run_fake_dut(link.port().path(), stop_dut); });
  std::this_thread::sleep_for(std::chrono::seconds(2));
  loop->stop();
  stop_dut.store(true);
  dut.join();
  pump->stop();

  EXPECT_EQ(hil::test::counted_allocations(), 0u)
      << (hil::test::counts_malloc() ? "malloc and operator new counted"
                                     : "operator new counted (sanitizer build)");
  if (hil::test::counts_locks()) {
    EXPECT_EQ(hil::test::counted_locks(), 0u) << "the loop thread took a lock";
  } else {
    std::printf("lock counting is off in sanitizer builds; the plain build checks it\n");
  }
  // Every feature really ran.
  const auto& r = task->results();
  EXPECT_GT(loop->stats().cycles, 5'000u);
  EXPECT_GT(r.sensor_frames, 1'000u);
  EXPECT_GT(r.actuator_frames, 100u);
  EXPECT_GT(r.telemetry_pushed, 1'000u);
  EXPECT_GT(r.max_abs_angle_rad, 0.08);  // judged from 5 deg on
  EXPECT_GT(publisher->published(), 1'000u);
  EXPECT_GT(pump->events().count(hil::rig::RigEventKind::kDutSilent), 0u);
  EXPECT_GT(pump->events().count(hil::rig::RigEventKind::kDutBack), 0u);
}

}  // namespace
