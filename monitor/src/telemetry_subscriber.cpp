#include "hil/monitor/telemetry_subscriber.hpp"

#include <algorithm>
#include <array>
#include <ctime>
#include <string>

#include "hil/monitor/telemetry_topic.hpp"
#include "hil/rt/clock.hpp"

#include "telemetry_codec.hpp"
#include "telemetry_dds.hpp"

namespace hil::monitor {

// Preallocated take buffers: hil_Telemetry has no pointer members (bounded string, fixed arrays),
// so dds_take deserialises straight into them and nothing needs to be returned or freed.
struct TelemetrySubscriber::Buffers {
  std::array<hil_Telemetry, kTakeBatch> samples{};
  std::array<void*, kTakeBatch> pointers{};
  std::array<dds_sample_info_t, kTakeBatch> infos{};
};

TelemetrySubscriber::TelemetrySubscriber(int domain_id, std::string_view watched_rig)
    : buffers_(std::make_unique<Buffers>()) {
  for (std::size_t i = 0; i < kTakeBatch; ++i) buffers_->pointers[i] = &buffers_->samples[i];
  participant_ = detail::create_participant(domain_id);
  try {
    const dds_entity_t topic = detail::create_topic(participant_);
    const detail::QosPtr qos = detail::make_telemetry_qos();
    const std::string user_data = std::string(kReaderRigUserDataPrefix) +
                                  std::string(watched_rig.empty() ? kAllRigs : watched_rig);
    dds_qset_userdata(qos.get(), user_data.data(), user_data.size());
    reader_ = dds_create_reader(participant_, topic, qos.get(), nullptr);
    if (reader_ < 0) detail::throw_dds_error("cannot create DDS reader for hil_telemetry", reader_);
    const dds_entity_t any_sample = dds_create_readcondition(reader_, DDS_ANY_STATE);
    if (any_sample < 0) detail::throw_dds_error("cannot create DDS read condition", any_sample);
    waitset_ = dds_create_waitset(participant_);
    if (waitset_ < 0) detail::throw_dds_error("cannot create DDS waitset", waitset_);
    const dds_return_t rc = dds_waitset_attach(waitset_, any_sample, reader_);
    if (rc < 0) detail::throw_dds_error("cannot attach DDS read condition", rc);
  } catch (...) {
    dds_delete(participant_);
    throw;
  }
}

TelemetrySubscriber::~TelemetrySubscriber() {
  dds_delete(participant_);
}

bool TelemetrySubscriber::wait_for_data(std::chrono::milliseconds timeout) {
  const dds_return_t rc = dds_waitset_wait(waitset_, nullptr, 0, detail::to_dds_duration(timeout));
  if (rc < 0) detail::throw_dds_error("DDS waitset wait failed", rc);
  return rc > 0;
}

std::size_t TelemetrySubscriber::take(std::span<ReceivedTelemetry> out) {
  const std::size_t max = std::min(out.size(), kTakeBatch);
  if (max == 0) return 0;
  const dds_return_t n = dds_take(reader_, buffers_->pointers.data(), buffers_->infos.data(), max,
                                  static_cast<uint32_t>(max));
  if (n < 0) detail::throw_dds_error("DDS take failed", n);
  const int64_t now_ns = rt::monotonic_ns();
  std::size_t filled = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    if (!buffers_->infos[i].valid_data) continue;  // instance state change only
    from_dds(buffers_->samples[i], out[filled]);
    out[filled].receive_time_ns = now_ns;
    ++filled;
  }
  return filled;
}

bool TelemetrySubscriber::wait_for_writer(std::chrono::milliseconds timeout) {
  return detail::wait_for_match(participant_, reader_, detail::MatchSide::kReader, timeout,
                                [] { return true; });
}

uint64_t TelemetrySubscriber::dds_samples_lost() {
  dds_sample_lost_status_t st{};
  const dds_return_t rc = dds_get_sample_lost_status(reader_, &st);
  if (rc < 0) detail::throw_dds_error("cannot read DDS sample-lost status", rc);
  return st.total_count;
}

}  // namespace hil::monitor
