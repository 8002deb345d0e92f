#pragma once
// DutLink over a SocketCAN raw socket (classic CAN or CAN FD), the CAN mapping of can_codec.hpp.
//
// - Receive filter: only the 32-ID block of the base (standard IDs, no RTR) and every error frame
//   class reach the socket; IDs outside the block are dropped by the kernel and never counted.
// - Receive timestamps: SO_TIMESTAMPNS (kernel, CLOCK_REALTIME) converted to CLOCK_MONOTONIC with
//   the REALTIME - MONOTONIC offset sampled at each receive() call (two vDSO reads, ~50 ns
//   apart); a converted time in the future or more than 1 s old (a clock step) falls back to the
//   read time and is counted in `timestamp_fallbacks`.
// - Send: a frame becomes 1..4 messages, queued whole in a 64-message TX ring and written at once.
//   ENOBUFS/EAGAIN (device queue full) stops the write, counts `enobufs` and leaves the messages
//   queued: they are retried by the next send()/receive()/flush() call, without ever blocking.
//   A frame that does not fit in the ring is dropped whole (tx_dropped).
// - Error frames are decoded and counted (CanStats). Bus-off, ENETDOWN (interface down) or a
//   missing carrier set kDown: TX is dropped (counted), and at most every 100 ms one ioctl checks
//   the interface (rebinding if it was re-created); IFF_UP + IFF_RUNNING, a "controller
//   restarted" error frame or a received data frame set kUp again (reconnects).
// - Actuator frames whose sensor_seq was never sent by this link (ahead of the newest sensor
//   frame, or more than kSensorSeqWindow behind) are dropped and counted `implausible_seq` once
//   this link has sent a sensor frame: a foreign sender on the block cannot steer the plant.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "hil/link/can_codec.hpp"
#include "hil/link/dut_link.hpp"

namespace hil::link {

class CanFrameLog;

struct CanLinkConfig {
  std::string iface = "vcan0";
  uint32_t id_base = kCanIdBaseDefault;
  bool fd = false;              // send CAN FD (the interface must have the CAN FD MTU, 72)
  bool bitrate_switch = false;  // FD: set BRS on sent frames
  CanFrameLog* log = nullptr;   // optional candump-format log of everything sent and received
};

struct CanStats {
  uint64_t messages_sent = 0;
  uint64_t messages_received = 0;  // data messages read (any ID the filter passed)
  uint64_t enobufs = 0;            // writes refused with ENOBUFS/EAGAIN (retried later)
  uint64_t tx_retries = 0;         // writes of a message that was refused before
  uint64_t tx_queue_full = 0;      // frames dropped because the TX ring had no room
  uint64_t kernel_rx_drops = 0;    // SO_RXQ_OVFL: messages the socket buffer dropped
  uint64_t timestamp_fallbacks = 0;
  uint64_t implausible_seq = 0;
  uint64_t error_frames = 0;
  uint64_t bus_off = 0;
  uint64_t error_passive = 0;  // RX or TX error counter reached 128
  uint64_t error_warning = 0;  // RX or TX error counter reached 96
  uint64_t back_to_error_active = 0;
  uint64_t arbitration_lost = 0;
  uint64_t controller_problems = 0;  // every CAN_ERR_CRTL frame
  uint64_t rx_overflow = 0;
  uint64_t tx_overflow = 0;
  uint64_t protocol_violations = 0;
  uint64_t ack_errors = 0;  // no ACK on transmission (nobody else on the bus)
  uint64_t transceiver_errors = 0;
  uint64_t tx_timeouts = 0;
  uint64_t bus_errors = 0;
  uint64_t restarts = 0;
  uint64_t netdown = 0;  // ENETDOWN/ENODEV seen on read or write
  uint64_t rebinds = 0;
  uint64_t log_drops = 0;  // log records the full log queue refused
  CanDecodeStats decode{};
};

class CanLink final : public DutLink {
 public:
  static constexpr std::size_t kTxRingMessages = 64;
  static constexpr std::size_t kRxBatch = 16;
  static constexpr int kMaxRxBatchesPerReceive = 4;
  static constexpr int64_t kRecoveryCheckInterval_ns = 100'000'000;
  static constexpr uint32_t kSensorSeqWindow = 4096;

  // Opens and binds the socket. Throws std::runtime_error naming the interface and the cause
  // (no such interface, no CAN in this kernel, FD requested on a classic interface, bad base).
  explicit CanLink(const CanLinkConfig& config);
  ~CanLink() override;
  CanLink(const CanLink&) = delete;
  CanLink& operator=(const CanLink&) = delete;

  // Encodes and writes (or queues) the frame's messages. False if dropped. RT-safe.
  bool send(const Frame& f) noexcept override;
  // Flushes TX, reads at most kMaxRxBatchesPerReceive x kRxBatch messages, delivers frames with
  // their kernel receive time (CLOCK_MONOTONIC). RT-safe.
  std::size_t receive(FrameHandler& handler) noexcept override;
  // Writes queued messages until the device refuses one. RT-safe.
  void flush() noexcept;

  LinkState state() const noexcept override { return state_; }
  const LinkStats& stats() const noexcept override { return stats_; }
  std::string_view name() const noexcept override { return config_.iface; }
  const CanStats& can_stats() const noexcept { return can_stats_; }
  const CanLinkConfig& config() const noexcept { return config_; }
  // The socket, for poll(2) in a DUT's main loop.
  int fd() const noexcept { return fd_; }
  std::size_t tx_pending() const noexcept { return static_cast<std::size_t>(tx_head_ - tx_tail_); }

 private:
  struct TxEntry {
    CanMessage message;
    bool frame_end = false;  // last message of its frame
  };

  void handle_error_frame(uint32_t can_id, const uint8_t* data) noexcept;
  void go_down() noexcept;
  void go_up() noexcept;
  void check_recovery(int64_t now_ns) noexcept;
  void drop_tx_queue() noexcept;
  bool plausible(const Frame& f) noexcept;
  void log(const CanMessage& m, uint32_t raw_id, int64_t realtime_ns, bool tx) noexcept;

  CanLinkConfig config_;
  CanMapping mapping_;
  CanDecoder decoder_;
  int fd_ = -1;
  int ifindex_ = 0;
  LinkState state_ = LinkState::kUp;
  LinkStats stats_{};
  CanStats can_stats_{};
  int64_t last_recovery_check_ns_ = 0;
  bool sent_sensor_ = false;
  uint32_t last_sensor_seq_ = 0;
  bool head_refused_ = false;  // the oldest queued message was refused once

  std::array<TxEntry, kTxRingMessages> tx_{};
  uint64_t tx_head_ = 0, tx_tail_ = 0;
};

}  // namespace hil::link
