#pragma once
// Reads the rig topics of rig_topics.hpp (timing, link, events, status) on an existing DDS
// participant. Not RT-safe. take_*() never block: hil-monitor calls them after each wait on the
// telemetry waitset (at least every 100 ms).

#include <cstdint>
#include <mutex>
#include <vector>

#include "hil/monitor/port_table.hpp"
#include "hil/monitor/rig_topics.hpp"

namespace hil::monitor {

class RigTopicsReader {
 public:
  // participant: a dds_entity_t owned by the caller that outlives this object.
  explicit RigTopicsReader(int32_t participant);
  ~RigTopicsReader();
  RigTopicsReader(const RigTopicsReader&) = delete;
  RigTopicsReader& operator=(const RigTopicsReader&) = delete;

  // Append every available sample (oldest first) and return how many were appended.
  std::size_t take(std::vector<TimingStatisticsSample>& out);
  std::size_t take(std::vector<LinkStatisticsSample>& out);
  std::size_t take(std::vector<EventSample>& out);
  // Status samples carry their writer's publication handle (RigStatusSample::writer_handle).
  std::size_t take(std::vector<RigStatusSample>& out);
  // Status writers (publication handles) that lost their liveliness or went away since the last
  // call (DDS_LIVELINESS_CHANGED_STATUS, one report per change). A rig that exits normally writes
  // "stopped" before its writer goes; one that vanished does not (RigDirectory::writers_gone).
  std::vector<uint64_t> take_gone_status_writers();
  // hil_ports: as received; RigDirectory::accept validates.
  std::size_t take(std::vector<PortTableSample>& out);

 private:
  int32_t timing_ = 0, link_ = 0, events_ = 0, status_ = 0, ports_ = 0;  // dds_entity_t readers
  std::mutex gone_mutex_;  // the listener runs on a Cyclone thread
  std::vector<uint64_t> gone_;

 public:
  // For the listener's trampoline (telemetry DDS types stay out of this header).
  void writer_gone(uint64_t handle);
};

}  // namespace hil::monitor
