#pragma once
// A SerialPort plus the frame codec, a bounded TX buffer and statistics: what the rig loop and
// hil-fw use to exchange frames.
//
// Link-down behaviour:
// - A hang-up (read/write reports kHangup: pty slave closed, pty master closed, USB device gone)
//   counts `hangups`, sets kDown, drops the decoder's partial frame and every queued TX byte
//   (the frames are counted in `tx_dropped`; the far side resynchronises on the next delimiter).
// - While down, send() drops (counted) and poll() makes at most one non-blocking read attempt per
//   call and returns; it never spins. The caller keeps calling poll() every loop cycle.
// - pty master (create_pty_master): the fd stays open; a read that returns EAGAIN or data (a new
//   slave opened the path) sets kUp and counts `reconnects`.
// - Device (open_device): the fd is closed on hang-up so the device node can go away. poll()
//   tries SerialPort::reopen() at most every kReopenInterval_ns (500 ms, first try 500 ms after
//   the hang-up); after a successful reopen the read attempt decides kUp as above. Note that a
//   pty slave path whose master went away may later name a different pty.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hil/link/frame_codec.hpp"
#include "hil/link/frames.hpp"
#include "hil/link/serial_port.hpp"

namespace hil::link {

struct LinkStats {
  uint64_t frames_sent = 0;      // frames completely written to the fd
  uint64_t frames_received = 0;  // frames delivered by poll()
  uint64_t tx_dropped = 0;       // frames not sent: TX buffer full, link down, or queued at hang-up
  uint64_t tx_invalid = 0;       // frames encode_frame rejected (channel_count out of range)
  uint64_t hangups = 0;          // kUp -> kDown transitions
  uint64_t reconnects = 0;       // kDown -> kUp transitions
  uint64_t reopen_attempts = 0;  // SerialPort::reopen() calls (device ports only)
  uint64_t io_errors = 0;        // read/write results with IoStatus::kError
  uint64_t read_calls = 0;       // read(2) syscalls made
  uint64_t write_calls = 0;      // write(2) syscalls made
  uint64_t bytes_sent = 0;
  uint64_t bytes_received = 0;
  DecodeStats decode{};
};

enum class LinkState { kUp, kDown };

class FramedLink {
 public:
  static constexpr std::size_t kTxBufferBytes = 4096;
  static constexpr std::size_t kReadChunkBytes = 512;
  static constexpr int kMaxReadsPerPoll = 8;
  static constexpr int64_t kReopenInterval_ns = 500'000'000;

  // Starts kUp (a pty master whose slave is not open yet reads EAGAIN, i.e. is up).
  explicit FramedLink(SerialPort port);

  // Encodes into the TX ring (whole frames only) and writes what the fd takes. Returns false if
  // the frame was dropped: link down, ring full, invalid frame (all counted). RT-safe.
  bool send(const Frame& f) noexcept;

  // Writes queued TX bytes the fd takes now. RT-safe.
  void flush() noexcept;

  // Flushes TX, then reads at most kMaxReadsPerPoll x kReadChunkBytes (stops early when a read
  // returns less) and calls on_frame(const Frame&) for each valid frame. While down: one read
  // attempt (see above). Returns the number of frames delivered. RT-safe.
  template <class OnFrame>
  std::size_t poll(OnFrame&& on_frame) noexcept {
    if (state_ == LinkState::kUp) flush();
    if (state_ == LinkState::kDown && !prepare_recovery()) return 0;
    std::size_t delivered = 0;
    std::array<uint8_t, kReadChunkBytes> buf;
    for (int i = 0; i < kMaxReadsPerPoll; ++i) {
      const IoResult r = read_once(buf);
      if (r.status != IoStatus::kOk) break;
      decoder_.feed(std::span<const uint8_t>(buf.data(), r.bytes), [&](const Frame& frame) {
        ++delivered;
        on_frame(frame);
      });
      if (r.bytes < buf.size()) break;
    }
    stats_.frames_received += delivered;
    stats_.decode = decoder_.stats();
    return delivered;
  }

  LinkState state() const noexcept { return state_; }
  const LinkStats& stats() const noexcept { return stats_; }
  // TX bytes queued but not yet written to the fd.
  std::size_t tx_pending_bytes() const noexcept {
    return static_cast<std::size_t>(tx_head_ - tx_tail_);
  }
  SerialPort& port() noexcept { return port_; }

 private:
  static constexpr std::size_t kMaxPendingFrames = kTxBufferBytes / kMinEncodedFrameSize;
  static_assert((kTxBufferBytes & (kTxBufferBytes - 1)) == 0, "ring size must be a power of two");
  static_assert((kMaxPendingFrames & (kMaxPendingFrames - 1)) == 0,
                "frame-end ring size must be a power of two");

  // One read(2) with state transitions (hang-up, reconnect) and counters.
  IoResult read_once(std::span<uint8_t> buf) noexcept;
  // While down: reopens a device port when due. False if there is no fd to read from.
  bool prepare_recovery() noexcept;
  void on_hangup() noexcept;
  void retire_written_frames() noexcept;

  SerialPort port_;
  FrameDecoder decoder_;
  LinkState state_ = LinkState::kUp;
  LinkStats stats_{};
  int64_t last_reopen_attempt_ns_ = 0;

  // TX ring: bytes [tx_tail_, tx_head_) are queued (free-running counters, index = counter & mask).
  std::array<uint8_t, kTxBufferBytes> tx_{};
  uint64_t tx_head_ = 0;
  uint64_t tx_tail_ = 0;
  // End counter of each queued frame, oldest first, so frames_sent/tx_dropped count whole frames.
  std::array<uint64_t, kMaxPendingFrames> frame_ends_{};
  uint64_t frames_queued_ = 0;
  uint64_t frames_retired_ = 0;
};

}  // namespace hil::link
