#include "hil/monitor/rig_topics_reader.hpp"

#include <array>

#include "rig_topics_codec.hpp"
#include "telemetry_dds.hpp"

namespace hil::monitor {

namespace {

dds_entity_t make_reader(dds_entity_t participant, const dds_topic_descriptor_t* type,
                         const char* name, dds_durability_kind_t durability, int depth) {
  const dds_entity_t topic = detail::create_topic(participant, type, name);
  const detail::QosPtr qos = detail::make_reliable_qos(durability, depth);
  const dds_entity_t r = dds_create_reader(participant, topic, qos.get(), nullptr);
  if (r < 0)
    detail::throw_dds_error((std::string("cannot create DDS reader for ") + name).c_str(), r);
  return r;
}

// The generated types have no pointer members: dds_take fills preallocated arrays.
template <class Dds, class Sample>
std::size_t take_all(dds_entity_t reader, std::vector<Sample>& out) {
  constexpr std::size_t kBatch = 32;
  std::array<Dds, kBatch> samples{};
  std::array<void*, kBatch> pointers{};
  std::array<dds_sample_info_t, kBatch> infos{};
  for (std::size_t i = 0; i < kBatch; ++i) pointers[i] = &samples[i];
  std::size_t total = 0;
  for (;;) {
    const dds_return_t n = dds_take(reader, pointers.data(), infos.data(), kBatch, kBatch);
    if (n < 0) detail::throw_dds_error("DDS take failed", n);
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
      if (!infos[i].valid_data) continue;
      Sample s;
      from_dds(samples[i], s);
      out.push_back(s);
      ++total;
    }
    if (static_cast<std::size_t>(n) < kBatch) return total;
  }
}

}  // namespace

RigTopicsReader::RigTopicsReader(int32_t participant) {
  timing_ = make_reader(participant, &hil_TimingStatistics_desc, kTimingTopicName,
                        DDS_DURABILITY_VOLATILE, kStatisticsHistoryDepth);
  link_ = make_reader(participant, &hil_LinkStatistics_desc, kLinkTopicName,
                      DDS_DURABILITY_VOLATILE, kStatisticsHistoryDepth);
  events_ = make_reader(participant, &hil_Event_desc, kEventTopicName,
                        DDS_DURABILITY_TRANSIENT_LOCAL, kEventHistoryDepth);
  status_ = make_reader(participant, &hil_RigStatus_desc, kStatusTopicName,
                        DDS_DURABILITY_TRANSIENT_LOCAL, kStatusHistoryDepth);
  ports_ = make_reader(participant, &hil_PortTable_desc, kPortsTopicName,
                       DDS_DURABILITY_TRANSIENT_LOCAL, kPortsHistoryDepth);
}

RigTopicsReader::~RigTopicsReader() {
  for (const dds_entity_t r : {timing_, link_, events_, status_, ports_}) dds_delete(r);
}

std::size_t RigTopicsReader::take(std::vector<TimingStatisticsSample>& out) {
  return take_all<hil_TimingStatistics>(timing_, out);
}
std::size_t RigTopicsReader::take(std::vector<LinkStatisticsSample>& out) {
  return take_all<hil_LinkStatistics>(link_, out);
}
std::size_t RigTopicsReader::take(std::vector<EventSample>& out) {
  return take_all<hil_Event>(events_, out);
}
std::size_t RigTopicsReader::take(std::vector<RigStatusSample>& out) {
  return take_all<hil_RigStatus>(status_, out);
}

std::size_t RigTopicsReader::take(std::vector<PortTableSample>& out) {
  return take_all<hil_PortTable>(ports_, out);
}

}  // namespace hil::monitor
