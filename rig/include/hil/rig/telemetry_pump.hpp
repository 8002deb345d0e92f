#pragma once
// Non-RT thread that drains the loop's telemetry queue into DDS, and the event queue into the log.
// It is the only consumer of both queues; the loop thread is the only producer.
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hil/monitor/port_table.hpp"
#include "hil/monitor/rig_topics_writer.hpp"
#include "hil/monitor/telemetry_publisher.hpp"
#include "hil/rig/event_log.hpp"
#include "hil/rig/rig_loop.hpp"
#include "hil/rt/rt_log_drain.hpp"

namespace hil::rig {

class TelemetryPump {
 public:
  // publisher may be null (telemetry disabled): samples are then drained and counted only.
  TelemetryPump(TelemetryQueue& telemetry, EventQueue& events,
                monitor::TelemetryPublisher* publisher);
  ~TelemetryPump();
  // Optional, before start(): the loop's RT log and timing snapshots are drained here too.
  void attach_rt_log(rt::RtLog* log);
  void attach_timing_queue(TimingQueue* queue) { timing_ = queue; }
  // Optional, before start(): publish the 1 Hz timing and link statistics and the events on the
  // rig topics (rig_topics.hpp); the link statistics come from `queue`.
  void attach_rig_topics(monitor::RigTopicsWriter* writer) { rig_topics_ = writer; }
  void attach_link_queue(LinkQueue* queue) { link_ = queue; }
  // Optional, before start(): the plant's port table, published once (topic hil_ports) on the
  // rig topics when the thread starts, before the first telemetry sample.
  void attach_port_table(const monitor::PortTableSample& table) { ports_ = table; }
  uint64_t timing_snapshots() const { return timing_snapshots_.load(); }
  // The newest timing snapshot (valid after stop()).
  const rt::TimingSnapshot& last_timing() const { return last_timing_; }
  // Optional, before start(): run the publisher thread at SCHED_FIFO priority (0: SCHED_OTHER,
  // the default). Below the loop's priority, so it never delays the loop; above the host's
  // ordinary work, so 10 kHz telemetry keeps draining on a loaded machine.
  void set_fifo_priority(int priority) { fifo_priority_ = priority; }
  // Starts the thread; with a priority set, returns "" when it was granted, otherwise the reason
  // (the thread then runs at SCHED_OTHER).
  std::string start();
  // Drains both queues completely, then joins.
  void stop();

  uint64_t samples_drained() const { return drained_.load(); }
  // Other rig instances seen with this rig's name (warned and published as duplicate_rig_name).
  uint64_t name_collisions() const { return name_collisions_.load(); }
  // How often the thread looks for them on hil_rig_status.
  static constexpr std::chrono::milliseconds kCollisionCheckPeriod{500};
  const RigEventLog& events() const { return events_log_; }  // after stop()

 private:
  void run();
  void drain();
  void check_name_collisions();

  TelemetryQueue& telemetry_;
  EventQueue& events_;
  monitor::TelemetryPublisher* publisher_;
  TimingQueue* timing_ = nullptr;
  monitor::RigTopicsWriter* rig_topics_ = nullptr;
  LinkQueue* link_ = nullptr;
  std::optional<monitor::PortTableSample> ports_;
  int64_t prev_timing_ns_ = 0;
  uint64_t prev_overruns_ = 0;
  bool have_timing_ = false;
  std::unique_ptr<rt::RtLogDrain> log_drain_;
  rt::TimingSnapshot last_timing_{};
  std::atomic<uint64_t> timing_snapshots_{0};
  RigEventLog events_log_;  // bounded: first and last events, counts per kind
  std::atomic<uint64_t> drained_{0};
  std::atomic<uint64_t> name_collisions_{0};
  std::atomic<bool> stop_{false};
  int fifo_priority_ = 0;
  std::thread thread_;
};

}  // namespace hil::rig
