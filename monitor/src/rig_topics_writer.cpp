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

template <class Dds, class Sample>
bool RigTopicsWriter::publish_numbered(Sample s, std::atomic<uint64_t>& seq, int32_t writer) {
  default_rig(s, rig_name_);
  s.seq = seq.fetch_add(1, std::memory_order_relaxed);
  Dds m{};
  to_dds(s, m);
  return write(writer, &m);
}

bool RigTopicsWriter::publish(TimingStatisticsSample s) {
  return publish_numbered<hil_TimingStatistics>(s, timing_seq_, timing_);
}

bool RigTopicsWriter::publish(LinkStatisticsSample s) {
  return publish_numbered<hil_LinkStatistics>(s, link_seq_, link_);
}

bool RigTopicsWriter::publish(EventSample e) {
  set_fixed(e.source, source_);
  return publish_numbered<hil_Event>(e, event_seq_, events_);
}

bool RigTopicsWriter::publish(RigStatusSample s) {
  return publish_numbered<hil_RigStatus>(s, status_seq_, status_);
}

bool RigTopicsWriter::publish(PortTableSample t) {
  return publish_numbered<hil_PortTable>(t, ports_seq_, ports_);
}

}  // namespace hil::monitor
