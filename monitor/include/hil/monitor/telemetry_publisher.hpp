#pragma once
// Publishes TelemetrySample on the DDS topic kTelemetryTopicName (Cyclone DDS C API).
//
// Not RT-safe: dds_write serialises, takes locks and (reliable QoS) may block up to 100 ms when
// flow control throttles the writer. Call publish() from a non-RT thread that drains a queue filled
// by the RT loop. The DDS configuration comes from CYCLONEDDS_URI, which the caller sets (or calls
// use_dds_config() first); see dds_config.hpp.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "hil/monitor/telemetry_sample.hpp"

namespace hil::monitor {

// Which matched readers TelemetryPublisher::wait_for_reader waits for (see the reader USER_DATA
// convention in telemetry_topic.hpp). Readers without that USER_DATA (other DDS tools) count as
// watching all rigs.
enum class ReaderInterest {
  kThisRigOrAllRigs,  // a reader watching this rig or all rigs
  kThisRigOnly,       // a reader watching exactly this rig (tests: ignores unrelated monitors)
};

class TelemetryPublisher {
 public:
  // Creates participant, topic and writer on domain_id. rig_name is the topic key: 1..31
  // characters, not "*". Throws std::runtime_error (with the dds_strretcode text for DDS failures).
  explicit TelemetryPublisher(std::string rig_name, int domain_id = 0);
  // Waits up to kShutdownAckTimeout for matched readers to acknowledge what was written (so the
  // last samples, including end_of_run, are not lost when the process exits), then deletes the
  // participant with everything it owns.
  ~TelemetryPublisher();
  TelemetryPublisher(const TelemetryPublisher&) = delete;
  TelemetryPublisher& operator=(const TelemetryPublisher&) = delete;

  // Same as hil::monitor::use_dds_config: sets CYCLONEDDS_URI=file://<abs path>; throws naming the
  // file if it does not exist. Call before constructing the first publisher of the process.
  static void use_dds_config(const std::string& path);

  static constexpr std::chrono::milliseconds kShutdownAckTimeout{1000};

  // Writes one sample. Returns false and counts an error if dds_write fails. Thread-safe.
  bool publish(const TelemetrySample& s);
  uint64_t published() const { return published_.load(std::memory_order_relaxed); }
  uint64_t errors() const { return errors_.load(std::memory_order_relaxed); }
  // dds_strretcode text of the most recent publish error ("" if none).
  const char* last_error() const;

  // True once a matching reader that watches this rig per interest is seen (publication matched
  // status) and every matched reader has acknowledged a handshake (a key-only dispose: readers see
  // an instance-state change, no sample), false on timeout. From then on published samples reach
  // those readers; a reader that matches later misses the samples before. Call it before the first
  // publish(). An unresponsive unrelated reader can make it time out (DDS drops such readers when
  // their lease expires). cancelled (if set; e.g. a stop request) is looked at every 100 ms and
  // ends the wait with false.
  bool wait_for_reader(std::chrono::milliseconds timeout,
                       ReaderInterest interest = ReaderInterest::kThisRigOrAllRigs,
                       const std::function<bool()>& cancelled = {});
  // True once all matched reliable readers acknowledged every sample written so far.
  bool wait_for_acks(std::chrono::milliseconds timeout);

  const std::string& rig_name() const { return rig_name_; }
  // The DDS participant (dds_entity_t), for the rig's other topics (RigTopicsWriter). Owned here.
  int32_t participant() const { return participant_; }

 private:
  std::string rig_name_;
  int32_t participant_ = 0;  // dds_entity_t
  int32_t writer_ = 0;       // dds_entity_t
  std::atomic<uint64_t> published_{0};
  std::atomic<uint64_t> errors_{0};
  std::atomic<int32_t> last_error_{0};  // dds_return_t
};

}  // namespace hil::monitor
