#include "hil/monitor/rig_topics_writer.hpp"

#include <array>
#include <random>
#include <utility>

#include "rig_topics_codec.hpp"
#include "telemetry_dds.hpp"

namespace hil::monitor {

namespace {

dds_entity_t make_writer(dds_entity_t participant, const dds_topic_descriptor_t* type,
                         const char* name, dds_durability_kind_t durability, int depth,
                         bool with_lease = false) {
  const dds_entity_t topic = detail::create_topic(participant, type, name);
  const detail::QosPtr qos = detail::make_reliable_qos(durability, depth);
  if (with_lease) {
    dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC,
                        detail::to_dds_duration(kRigLivelinessLease));
  }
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
                        DDS_DURABILITY_TRANSIENT_LOCAL, kStatusHistoryDepth, true);
  ports_ = make_writer(participant, &hil_PortTable_desc, kPortsTopicName,
                       DDS_DURABILITY_TRANSIENT_LOCAL, kPortsHistoryDepth);
  std::random_device entropy;
  while (instance_id_ == 0)
    instance_id_ = (static_cast<uint64_t>(entropy()) << 32) ^ static_cast<uint64_t>(entropy());
  if (!rig_name_.empty()) {
    const dds_entity_t topic =
        detail::create_topic(participant, &hil_RigStatus_desc, kStatusTopicName);
    const detail::QosPtr qos =
        detail::make_reliable_qos(DDS_DURABILITY_TRANSIENT_LOCAL, kStatusReaderHistoryDepth);
    status_reader_ = dds_create_reader(participant, topic, qos.get(), nullptr);
    if (status_reader_ < 0)
      detail::throw_dds_error("cannot create DDS reader for hil_rig_status", status_reader_);
  }
}

RigTopicsWriter::~RigTopicsWriter() {
  if (status_reader_ > 0) dds_delete(status_reader_);
  for (const dds_entity_t w : {ports_, status_, events_, link_, timing_}) {
    dds_wait_for_acks(w, DDS_SECS(1) / 4);
    dds_delete(w);
  }
}

std::vector<RigStatusSample> RigTopicsWriter::take_name_collisions() {
  std::vector<RigStatusSample> out;
  if (status_reader_ <= 0) return out;
  constexpr std::size_t kBatch = 8;
  std::array<hil_RigStatus, kBatch> samples{};
  std::array<void*, kBatch> pointers{};
  std::array<dds_sample_info_t, kBatch> infos{};
  for (std::size_t i = 0; i < kBatch; ++i) pointers[i] = &samples[i];
  for (;;) {
    const dds_return_t n = dds_take(status_reader_, pointers.data(), infos.data(), kBatch, kBatch);
    if (n <= 0) return out;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
      if (!infos[i].valid_data) continue;
      RigStatusSample s;
      from_dds(samples[i], s);
      if (view(s.rig_name) != rig_name_ || s.instance_id == instance_id_) continue;
      if (other_instances_.insert(s.instance_id).second) out.push_back(s);
    }
    if (static_cast<std::size_t>(n) < kBatch) return out;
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
  s.instance_id = instance_id_;
  return publish_numbered<hil_RigStatus>(s, status_seq_, status_);
}

bool RigTopicsWriter::publish(PortTableSample t) {
  return publish_numbered<hil_PortTable>(t, ports_seq_, ports_);
}

}  // namespace hil::monitor
