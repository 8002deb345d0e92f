#include "hil/monitor/rig_topics_reader.hpp"

#include <array>
#include <stdexcept>
#include <type_traits>

#include <memory>

#include "rig_topics_codec.hpp"
#include "telemetry_dds.hpp"

namespace hil::monitor {

namespace {

dds_entity_t make_reader(dds_entity_t participant, const dds_topic_descriptor_t* type,
                         const char* name, dds_durability_kind_t durability, int depth,
                         const dds_listener_t* listener = nullptr) {
  const dds_entity_t topic = detail::create_topic(participant, type, name);
  const detail::QosPtr qos = detail::make_reliable_qos(durability, depth);
  const dds_entity_t r = dds_create_reader(participant, topic, qos.get(), listener);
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
      if constexpr (std::is_same_v<Sample, RigStatusSample>)
        s.writer_handle = infos[i].publication_handle;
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
  struct ListenerDeleter {
    void operator()(dds_listener_t* l) const noexcept { dds_delete_listener(l); }
  };
  const std::unique_ptr<dds_listener_t, ListenerDeleter> listener(dds_create_listener(this));
  if (!listener) throw std::runtime_error("cannot allocate DDS listener");
  dds_lset_liveliness_changed(
      listener.get(), [](dds_entity_t, dds_liveliness_changed_status_t st, void* self) {
        // A writer that became not alive (lease expired) or went away while alive (deleted,
        // unmatched): either way it no longer speaks for its rig.
        if (st.not_alive_count_change > 0 ||
            (st.alive_count_change < 0 && st.not_alive_count_change == 0))
          static_cast<RigTopicsReader*>(self)->writer_gone(st.last_publication_handle);
      });
  status_ = make_reader(participant, &hil_RigStatus_desc, kStatusTopicName,
                        DDS_DURABILITY_TRANSIENT_LOCAL, kStatusReaderHistoryDepth, listener.get());
  ports_ = make_reader(participant, &hil_PortTable_desc, kPortsTopicName,
                       DDS_DURABILITY_TRANSIENT_LOCAL, kPortsHistoryDepth);
}

void RigTopicsReader::writer_gone(uint64_t handle) {
  const std::lock_guard<std::mutex> lock(gone_mutex_);
  gone_.push_back(handle);
}

std::vector<uint64_t> RigTopicsReader::take_gone_status_writers() {
  const std::lock_guard<std::mutex> lock(gone_mutex_);
  std::vector<uint64_t> out;
  out.swap(gone_);
  return out;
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
