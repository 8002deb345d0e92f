#pragma once
// DDS set-up shared by TelemetryPublisher and TelemetrySubscriber. Private to hil_monitor.

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include <dds/dds.h>

namespace hil::monitor::detail {

// Throws std::runtime_error "<what>: <dds_strretcode(rc)>".
[[noreturn]] void throw_dds_error(const char* what, dds_return_t rc);

// Participant on domain_id (0..232). The error names CYCLONEDDS_URI, the usual culprit.
dds_entity_t create_participant(int domain_id);
// The telemetry topic (type hil_Telemetry) in participant.
dds_entity_t create_topic(dds_entity_t participant);
// Any topic of this library (rig_topics.idl) in participant.
dds_entity_t create_topic(dds_entity_t participant, const dds_topic_descriptor_t* type,
                          const char* name);

struct QosDeleter {
  void operator()(dds_qos_t* q) const noexcept { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;
// Reliable, volatile, keep-last kTelemetryHistoryDepth (reasons in telemetry_topic.hpp).
QosPtr make_telemetry_qos();
// Reliable, keep-last depth, the given durability (the other topics, rig_topics.hpp).
QosPtr make_reliable_qos(dds_durability_kind_t durability, int depth);

enum class MatchSide { kWriter, kReader };
// Blocks until the writer's publication-matched (or the reader's subscription-matched) status
// shows at least one current match and accept() returns true, or timeout passes. accept() is
// evaluated again whenever the set of matches changes. cancelled (if set) is looked at every
// kCancelPollPeriod; true ends the wait (returns false).
inline constexpr std::chrono::milliseconds kCancelPollPeriod{100};
bool wait_for_match(dds_entity_t participant, dds_entity_t entity, MatchSide side,
                    std::chrono::milliseconds timeout, const std::function<bool()>& accept,
                    const std::function<bool()>& cancelled = {});

// The USER_DATA QoS of the reader matched by writer with handle reader, "" if it has none.
std::string matched_reader_user_data(dds_entity_t writer, dds_instance_handle_t reader);

// Clamped to [0, DDS_INFINITY).
dds_duration_t to_dds_duration(std::chrono::nanoseconds d);

}  // namespace hil::monitor::detail
