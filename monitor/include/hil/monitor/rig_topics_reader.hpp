#pragma once
// Reads the rig topics of rig_topics.hpp (timing, link, events, status) on an existing DDS
// participant. Not RT-safe. take_*() never block: hil-monitor calls them after each wait on the
// telemetry waitset (at least every 100 ms).

#include <cstdint>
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
  std::size_t take(std::vector<RigStatusSample>& out);
  // hil_ports: as received; RigDirectory::accept validates.
  std::size_t take(std::vector<PortTableSample>& out);

 private:
  int32_t timing_ = 0, link_ = 0, events_ = 0, status_ = 0, ports_ = 0;  // dds_entity_t readers
};

}  // namespace hil::monitor
