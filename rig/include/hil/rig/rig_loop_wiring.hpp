#pragma once
// The one place that wires a RigLoop: its queues (telemetry, events, RT log, timing and link
// statistics), the task and the periodic loop that runs it. Used by hil-rig, bench-timing and the
// tests, so that all three run the same loop.
#include <memory>

#include "hil/link/dut_link.hpp"
#include "hil/plant/plant.hpp"
#include "hil/rig/rig_loop.hpp"
#include "hil/rig/telemetry_pump.hpp"
#include "hil/rt/periodic_loop.hpp"
#include "hil/rt/rt_log.hpp"

namespace hil::rig {

class RigLoopWiring {
 public:
  // Allocates every queue (setup time; the loop thread never allocates).
  RigLoopWiring(const RigLoopConfig& config, plant::Plant& plant, link::DutLink& link);

  RigLoop& task() noexcept { return *task_; }
  TelemetryQueue& telemetry_queue() noexcept { return *telemetry_; }
  EventQueue& event_queue() noexcept { return *events_; }

  // The periodic loop that runs `outer`: the task itself, or a wrapper that calls it (a cycle
  // counter, a test's allocation counter). Call once; the task then reads the loop's statistics.
  rt::PeriodicLoop& make_loop(const rt::LoopConfig& config, rt::CyclicTask& outer);
  rt::PeriodicLoop& make_loop(const rt::LoopConfig& config) { return make_loop(config, *task_); }
  rt::PeriodicLoop& loop() noexcept { return *loop_; }

  // The pump drains every queue of this loop (before the pump starts).
  void attach(TelemetryPump& pump) noexcept;
  // A pump for these queues publishing through `publisher` (may be null: drained, counted only).
  std::unique_ptr<TelemetryPump> make_pump(monitor::TelemetryPublisher* publisher);

 private:
  std::unique_ptr<TelemetryQueue> telemetry_ = std::make_unique<TelemetryQueue>();
  std::unique_ptr<EventQueue> events_ = std::make_unique<EventQueue>();
  std::unique_ptr<LinkQueue> link_stats_ = std::make_unique<LinkQueue>();
  std::unique_ptr<TimingQueue> timing_ = std::make_unique<TimingQueue>();
  std::unique_ptr<rt::RtLog> log_ = std::make_unique<rt::RtLog>();
  std::unique_ptr<RigLoop> task_;
  std::unique_ptr<rt::PeriodicLoop> loop_;
};

}  // namespace hil::rig
