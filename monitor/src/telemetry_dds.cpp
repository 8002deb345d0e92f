#include "telemetry_dds.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "hil/monitor/telemetry_topic.hpp"
#include "telemetry.h"

namespace hil::monitor::detail {

namespace {
// RTPS port mapping (7400 + 250 * domain) leaves room for domains 0..232.
constexpr int kMaxDomainId = 232;
}  // namespace

void throw_dds_error(const char* what, dds_return_t rc) {
  throw std::runtime_error(std::string(what) + ": " + dds_strretcode(rc));
}

dds_entity_t create_participant(int domain_id) {
  if (domain_id < 0 || domain_id > kMaxDomainId) {
    throw std::runtime_error("DDS domain id " + std::to_string(domain_id) + " out of range 0.." +
                             std::to_string(kMaxDomainId));
  }
  const dds_entity_t p =
      dds_create_participant(static_cast<dds_domainid_t>(domain_id), nullptr, nullptr);
  if (p < 0) {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    throw std::runtime_error("cannot create DDS participant on domain " +
                             std::to_string(domain_id) + ": " + dds_strretcode(p) +
                             " (CYCLONEDDS_URI=" + (uri ? uri : "<unset>") +
                             "; Cyclone DDS logs the cause above)");
  }
  return p;
}

dds_entity_t create_topic(dds_entity_t participant) {
  const dds_entity_t t =
      dds_create_topic(participant, &hil_Telemetry_desc, kTelemetryTopicName, nullptr, nullptr);
  if (t < 0) throw_dds_error("cannot create DDS topic hil_telemetry", t);
  return t;
}

dds_entity_t create_topic(dds_entity_t participant, const dds_topic_descriptor_t* type,
                          const char* name) {
  const dds_entity_t t = dds_create_topic(participant, type, name, nullptr, nullptr);
  if (t < 0) throw_dds_error((std::string("cannot create DDS topic ") + name).c_str(), t);
  return t;
}

QosPtr make_reliable_qos(dds_durability_kind_t durability, int depth) {
  QosPtr q(dds_create_qos());
  if (!q) throw std::runtime_error("cannot allocate DDS QoS");
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q.get(), durability);
  // Cyclone keeps what a transient-local writer replays to late readers per its durability-service
  // history (default keep-last 1), not per the history QoS: without this a late monitor got only
  // the newest event of a rig (measured, RigTopicsRoundTrip).
  if (durability == DDS_DURABILITY_TRANSIENT_LOCAL) {
    dds_qset_durability_service(q.get(), 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  return q;
}

QosPtr make_telemetry_qos() {
  QosPtr q(dds_create_qos());
  if (!q) throw std::runtime_error("cannot allocate DDS QoS");
  // max_blocking_time bounds how long dds_write may block when the writer history is full.
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, kTelemetryHistoryDepth);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  return q;
}

dds_duration_t to_dds_duration(std::chrono::nanoseconds d) {
  if (d.count() <= 0) return 0;
  if (d.count() >= DDS_INFINITY) return DDS_INFINITY - 1;
  return d.count();
}

bool wait_for_match(dds_entity_t participant, dds_entity_t entity, MatchSide side,
                    std::chrono::milliseconds timeout, const std::function<bool()>& accept,
                    const std::function<bool()>& cancelled) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const uint32_t mask =
      side == MatchSide::kWriter ? DDS_PUBLICATION_MATCHED_STATUS : DDS_SUBSCRIPTION_MATCHED_STATUS;
  dds_return_t rc = dds_set_status_mask(entity, mask);
  if (rc < 0) throw_dds_error("cannot set DDS status mask", rc);
  const dds_entity_t waitset = dds_create_waitset(participant);
  if (waitset < 0) throw_dds_error("cannot create DDS waitset", waitset);
  struct WaitsetGuard {
    dds_entity_t ws;
    ~WaitsetGuard() { dds_delete(ws); }
  } guard{waitset};
  rc = dds_waitset_attach(waitset, entity, entity);
  if (rc < 0) throw_dds_error("cannot attach to DDS waitset", rc);

  for (;;) {
    // Reading the status resets its "changed" flag, so the wait below blocks until a new change.
    uint32_t current = 0;
    if (side == MatchSide::kWriter) {
      dds_publication_matched_status_t st;
      rc = dds_get_publication_matched_status(entity, &st);
      current = st.current_count;
    } else {
      dds_subscription_matched_status_t st;
      rc = dds_get_subscription_matched_status(entity, &st);
      current = st.current_count;
    }
    if (rc < 0) throw_dds_error("cannot read DDS matched status", rc);
    if (current > 0 && accept()) return true;
    if (cancelled && cancelled()) return false;
    auto remaining = deadline - std::chrono::steady_clock::now();
    if (remaining <= std::chrono::nanoseconds::zero()) return false;
    if (cancelled) remaining = std::min<std::chrono::nanoseconds>(remaining, kCancelPollPeriod);
    rc = dds_waitset_wait(waitset, nullptr, 0, to_dds_duration(remaining));
    if (rc < 0) throw_dds_error("DDS waitset wait failed", rc);
  }
}

}  // namespace hil::monitor::detail

namespace hil::monitor::detail {

std::string matched_reader_user_data(dds_entity_t writer, dds_instance_handle_t reader) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(writer, reader);
  if (ep == nullptr) return {};  // unmatched in the meantime
  std::string text;
  void* value = nullptr;
  size_t size = 0;
  if (ep->qos != nullptr && dds_qget_userdata(ep->qos, &value, &size) && value != nullptr) {
    text.assign(static_cast<const char*>(value), size);
    dds_free(value);
  }
  dds_builtintopic_free_endpoint(ep);
  return text;
}

}  // namespace hil::monitor::detail
