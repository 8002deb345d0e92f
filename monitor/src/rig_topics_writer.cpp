#include "hil/monitor/rig_topics_writer.hpp"

#include <utility>

#include "rig_topics_codec.hpp"
#include "telemetry_dds.hpp"

namespace hil::monitor {

namespace {

dds_entity_t make_writer(dds_entity_t participant, const dds_topic_descriptor_t* type,
                         const char* name, dds_durability_kind_t durability, int depth) {
  const dds_entity_t topic = detail::create_topic(participant, type, name);
  const detail::QosPtr qos = detail::make_reliable_qos(durability, depth);
  const dds_entity_t w = dds_create_writer(participant, topic, qos.get(), nullptr);
  if (w < 0)
    detail::throw_dds_error((std::string("cannot create DDS writer for ") + name).c_str(), w);
  return w;
}

template <class Sample>
void default_rig(Sample& s, const std::string& rig) {
  if (view(s.rig_name).empty()) set_fixed(s.rig_name, rig);
}

}  // namespace

RigTopicsWriter::RigTopicsWriter(int32_t participant, std::string rig_name, std::string source)
    : rig_name_(std::move(rig_name)), source_(std::move(source)) {
  timing_ = make_writer(participant, &hil_TimingStatistics_desc, kTimingTopicName,
                        DDS_DURABILITY_VOLATILE, kStatisticsHistoryDepth);
  link_ = make_writer(participant, &hil_LinkStatistics_desc, kLinkTopicName,
                      DDS_DURABILITY_VOLATILE, kStatisticsHistoryDepth);
  events_ = make_writer(participant, &hil_Event_desc, kEventTopicName,
                        DDS_DURABILITY_TRANSIENT_LOCAL, kEventHistoryDepth);
  status_ = make_writer(participant, &hil_RigStatus_desc, kStatusTopicName,
                        DDS_DURABILITY_TRANSIENT_LOCAL, kStatusHistoryDepth);
  ports_ = make_writer(participant, &hil_PortTable_desc, kPortsTopicName,
                       DDS_DURABILITY_TRANSIENT_LOCAL, kPortsHistoryDepth);
}

RigTopicsWriter::~RigTopicsWriter() {
  for (const dds_entity_t w : {ports_, status_, events_, link_, timing_}) {
    dds_wait_for_acks(w, DDS_SECS(1) / 4);
    dds_delete(w);
  }
}

bool RigTopicsWriter::write(int32_t writer, const void* sample) {
  if (dds_write(writer, sample) != DDS_RETCODE_OK) {
    errors_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

bool RigTopicsWriter::publish(TimingStatisticsSample s) {
  default_rig(s, rig_name_);
  s.seq = timing_seq_.fetch_add(1, std::memory_order_relaxed);
  hil_TimingStatistics m{};
  to_dds(s, m);
  return write(timing_, &m);
}

bool RigTopicsWriter::publish(LinkStatisticsSample s) {
  default_rig(s, rig_name_);
  s.seq = link_seq_.fetch_add(1, std::memory_order_relaxed);
  hil_LinkStatistics m{};
  to_dds(s, m);
  return write(link_, &m);
}

bool RigTopicsWriter::publish(EventSample e) {
  default_rig(e, rig_name_);
  set_fixed(e.source, source_);
  e.seq = event_seq_.fetch_add(1, std::memory_order_relaxed);
  hil_Event m{};
  to_dds(e, m);
  return write(events_, &m);
}

bool RigTopicsWriter::publish(RigStatusSample s) {
  default_rig(s, rig_name_);
  s.seq = status_seq_.fetch_add(1, std::memory_order_relaxed);
  hil_RigStatus m{};
  to_dds(s, m);
  return write(status_, &m);
}

bool RigTopicsWriter::publish(PortTableSample t) {
  default_rig(t, rig_name_);
  t.seq = ports_seq_.fetch_add(1, std::memory_order_relaxed);
  hil_PortTable m{};
  to_dds(t, m);
  return write(ports_, &m);
}

}  // namespace hil::monitor
