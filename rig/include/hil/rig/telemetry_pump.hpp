#pragma once
// Non-RT thread that drains the loop's telemetry queue into DDS, and the event queue into the log.
// It is the only consumer of both queues; the loop thread is the only producer.
#include <atomic>
#include <thread>
#include <vector>

#include "hil/monitor/telemetry_publisher.hpp"
#include "hil/rig/rig_loop.hpp"

namespace hil::rig {

class TelemetryPump {
 public:
  // publisher may be null (telemetry disabled): samples are then drained and counted only.
  TelemetryPump(TelemetryQueue& telemetry, EventQueue& events, monitor::TelemetryPublisher* publisher);
  ~TelemetryPump();
  void start();
  // Drains both queues completely, then joins.
  void stop();

  uint64_t samples_drained() const { return drained_.load(); }
  const std::vector<RigEvent>& events() const { return events_log_; }  // after stop()

 private:
  void run();
  void drain();

  TelemetryQueue& telemetry_;
  EventQueue& events_;
  monitor::TelemetryPublisher* publisher_;
  std::vector<RigEvent> events_log_;
  std::atomic<uint64_t> drained_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace hil::rig
