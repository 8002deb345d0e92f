#pragma once
// Receives TelemetrySample from all rigs on the DDS topic kTelemetryTopicName (Cyclone DDS C API).
// Not RT-safe. Same QoS as TelemetryPublisher; configuration from CYCLONEDDS_URI (dds_config.hpp).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "hil/monitor/received_telemetry.hpp"

namespace hil::monitor {

class TelemetrySubscriber {
 public:
  // Samples taken per dds_take call into preallocated buffers.
  static constexpr std::size_t kTakeBatch = 256;

  // Creates participant, topic, reader and a waitset on domain_id. watched_rig (empty: all rigs)
  // is announced to publishers in the reader's USER_DATA (telemetry_topic.hpp) so that their
  // wait_for_reader() can wait for this reader; take() still returns the samples of every rig.
  // Throws std::runtime_error with the dds_strretcode text.
  explicit TelemetrySubscriber(int domain_id = 0, std::string_view watched_rig = {});
  ~TelemetrySubscriber();  // deletes the participant with everything it owns
  TelemetrySubscriber(const TelemetrySubscriber&) = delete;
  TelemetrySubscriber& operator=(const TelemetrySubscriber&) = delete;

  // Blocks until samples are available or timeout passes. True if samples are available.
  bool wait_for_data(std::chrono::milliseconds timeout);
  // Takes up to min(out.size(), kTakeBatch) samples, oldest first, stamping each with the
  // CLOCK_MONOTONIC time of the take. Skips DDS state-only samples (writer gone, disposed).
  // Returns the number of entries filled. No heap allocation.
  std::size_t take(std::span<ReceivedTelemetry> out);

  // True once at least one matching writer is seen (subscription matched status).
  bool wait_for_writer(std::chrono::milliseconds timeout);
  // DDS's own sample-lost count (cumulative). Overwrites in keep-last history are NOT counted
  // here: use the sequence numbers.
  uint64_t dds_samples_lost();
  // The DDS participant (dds_entity_t), for the other topics (RigTopicsReader/Writer). Owned here.
  int32_t participant() const { return participant_; }

 private:
  struct Buffers;
  int32_t participant_ = 0;  // dds_entity_t
  int32_t reader_ = 0;
  int32_t waitset_ = 0;
  std::unique_ptr<Buffers> buffers_;
};

}  // namespace hil::monitor
