#pragma once
// Writes the rig topics of rig_topics.hpp (timing, link, events, status) and hil_ports on an
// existing DDS participant. Not RT-safe (dds_write): the rig calls it from its publisher thread and
// from main before/after the loop runs; hil-monitor writes its check events with it. Thread-safe.

#include <atomic>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "hil/monitor/port_table.hpp"
#include "hil/monitor/rig_topics.hpp"

namespace hil::monitor {

class RigTopicsWriter {
 public:
  // participant: a dds_entity_t owned by the caller (TelemetryPublisher::participant() or
  // TelemetrySubscriber::participant()) that outlives this object. rig_name: put into every
  // sample whose rig_name is empty. source: the events' source ("rig", "monitor:<host>:<pid>").
  // Throws std::runtime_error on DDS failures.
  RigTopicsWriter(int32_t participant, std::string rig_name, std::string source);
  // Waits up to 1 s for readers to acknowledge what was written (the last status and events
  // reach them when the process exits right after), then deletes the writers.
  ~RigTopicsWriter();
  RigTopicsWriter(const RigTopicsWriter&) = delete;
  RigTopicsWriter& operator=(const RigTopicsWriter&) = delete;

  // Each assigns the sample's seq (+1 per sample of that topic) and, if empty, rig_name. False
  // (and counted in errors()) if dds_write fails.
  bool publish(TimingStatisticsSample s);
  bool publish(LinkStatisticsSample s);
  bool publish(EventSample e);
  bool publish(RigStatusSample s);
  bool publish(PortTableSample t);  // topic hil_ports (port_table.hpp)

  // This process's random, non-zero instance id, put into every status sample.
  uint64_t instance_id() const { return instance_id_; }
  // Other rig instances with this writer's rig name on the domain (their status samples, each
  // instance once, the first time it is seen). Empty for a writer without a rig name (the
  // monitor's). Never blocks; not RT-safe (dds_take): the rig's publisher thread calls it.
  std::vector<RigStatusSample> take_name_collisions();

  uint64_t errors() const { return errors_.load(std::memory_order_relaxed); }
  uint64_t events_published() const { return event_seq_.load(std::memory_order_relaxed); }

 private:
  bool write(int32_t writer, const void* sample);
  // The rig's name if the sample has none, the next seq of its topic, the DDS type, the write.
  template <class Dds, class Sample>
  bool publish_numbered(Sample s, std::atomic<uint64_t>& seq, int32_t writer);

  std::string rig_name_, source_;
  uint64_t instance_id_ = 0;
  int32_t status_reader_ = 0;           // hil_rig_status, for take_name_collisions()
  std::set<uint64_t> other_instances_;  // already reported by take_name_collisions()
  int32_t timing_ = 0, link_ = 0, events_ = 0, status_ = 0, ports_ = 0;  // dds_entity_t writers
  std::atomic<uint64_t> timing_seq_{0}, link_seq_{0}, event_seq_{0}, status_seq_{0}, ports_seq_{0};
  std::atomic<uint64_t> errors_{0};
};

}  // namespace hil::monitor
