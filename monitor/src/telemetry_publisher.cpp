#include "hil/monitor/telemetry_publisher.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "hil/monitor/dds_config.hpp"
#include "hil/monitor/telemetry_topic.hpp"
#include "telemetry_codec.hpp"
#include "telemetry_dds.hpp"

namespace hil::monitor {

TelemetryPublisher::TelemetryPublisher(std::string rig_name, int domain_id)
    : rig_name_(std::move(rig_name)) {
  if (rig_name_.empty() || rig_name_.size() > kMaxRigNameLength) {
    throw std::runtime_error("rig name '" + rig_name_ + "' has " +
                             std::to_string(rig_name_.size()) + " characters; allowed 1.." +
                             std::to_string(kMaxRigNameLength));
  }
  if (rig_name_ == kAllRigs) {
    throw std::runtime_error("rig name '*' is reserved (it means all rigs)");
  }
  participant_ = detail::create_participant(domain_id);
  try {
    const dds_entity_t topic = detail::create_topic(participant_);
    const detail::QosPtr qos = detail::make_telemetry_qos();
    writer_ = dds_create_writer(participant_, topic, qos.get(), nullptr);
    if (writer_ < 0) detail::throw_dds_error("cannot create DDS writer for hil_telemetry", writer_);
  } catch (...) {
    dds_delete(participant_);
    throw;
  }
}

TelemetryPublisher::~TelemetryPublisher() {
  // Reliable delivery of the tail (end_of_run) needs the writer alive until readers acked it.
  dds_wait_for_acks(writer_, detail::to_dds_duration(kShutdownAckTimeout));
  dds_delete(participant_);
}

void TelemetryPublisher::use_dds_config(const std::string& path) {
  hil::monitor::use_dds_config(path);
}

bool TelemetryPublisher::publish(const TelemetrySample& s) {
  hil_Telemetry msg;
  to_dds(rig_name_, s, msg);
  const dds_return_t rc = dds_write(writer_, &msg);
  if (rc != DDS_RETCODE_OK) {
    last_error_.store(rc, std::memory_order_relaxed);
    errors_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  published_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

const char* TelemetryPublisher::last_error() const {
  const dds_return_t rc = last_error_.load(std::memory_order_relaxed);
  return rc == DDS_RETCODE_OK ? "" : dds_strretcode(rc);
}

bool TelemetryPublisher::wait_for_reader(std::chrono::milliseconds timeout, ReaderInterest interest,
                                         const std::function<bool()>& cancelled) {
  const auto watches_this_rig = [this, interest] {
    std::array<dds_instance_handle_t, 64> readers{};
    const dds_return_t n = dds_get_matched_subscriptions(writer_, readers.data(), readers.size());
    if (n < 0) detail::throw_dds_error("cannot list matched DDS readers", n);
    const auto count = std::min(static_cast<std::size_t>(n), readers.size());
    for (std::size_t i = 0; i < count; ++i) {
      const std::string user_data = detail::matched_reader_user_data(writer_, readers[i]);
      if (!user_data.starts_with(kReaderRigUserDataPrefix)) {
        if (interest == ReaderInterest::kThisRigOrAllRigs) return true;  // not a hil reader
        continue;
      }
      const std::string_view rig =
          std::string_view(user_data).substr(kReaderRigUserDataPrefix.size());
      if (rig == rig_name_) return true;
      if (rig == kAllRigs && interest == ReaderInterest::kThisRigOrAllRigs) return true;
    }
    return false;
  };
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!detail::wait_for_match(participant_, writer_, detail::MatchSide::kWriter, timeout,
                              watches_this_rig, cancelled)) {
    return false;
  }
  // Handshake: the writer can match a reader before that reader has discovered the writer, and
  // the first samples then got lost now and then (1 run in 25 under ctest -j2). An ACK can only
  // come from a reader that knows the writer, so acknowledging a key-only dispose (readers see an
  // instance-state change, no data; TelemetrySubscriber::take skips it) proves that the samples
  // published from now on reach every matched reader.
  hil_Telemetry key{};
  to_dds(rig_name_, TelemetrySample{}, key);
  const dds_return_t rc = dds_dispose(writer_, &key);
  if (rc < 0) detail::throw_dds_error("cannot write the DDS reader handshake (dispose)", rc);
  // A matched reader that never acknowledges (a stopped monitor) must not hold a cancel either.
  for (;;) {
    const auto remaining = std::max(std::chrono::steady_clock::duration::zero(),
                                    deadline - std::chrono::steady_clock::now());
    const auto slice = cancelled ? std::min<std::chrono::steady_clock::duration>(
                                       remaining, detail::kCancelPollPeriod)
                                 : remaining;
    const dds_return_t acked = dds_wait_for_acks(writer_, detail::to_dds_duration(slice));
    if (acked == DDS_RETCODE_OK) return true;
    if (acked != DDS_RETCODE_TIMEOUT || slice == remaining || (cancelled && cancelled())) {
      return false;
    }
  }
}

bool TelemetryPublisher::wait_for_acks(std::chrono::milliseconds timeout) {
  return dds_wait_for_acks(writer_, detail::to_dds_duration(timeout)) == DDS_RETCODE_OK;
}

}  // namespace hil::monitor
