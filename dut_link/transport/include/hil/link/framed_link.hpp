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
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hil/link/dut_link.hpp"
#include "hil/link/frame_codec.hpp"
#include "hil/link/frames.hpp"
#include "hil/link/serial_port.hpp"

namespace hil::link {

class FramedLink final : public DutLink {
 public:
  static constexpr std::size_t kTxBufferBytes = 4096;
  static constexpr std::size_t kReadChunkBytes = 512;
  static constexpr int kMaxReadsPerPoll = 8;
  static constexpr int64_t kReopenInterval_ns = 500'000'000;

  // Starts kUp (a pty master whose slave is not open yet reads EAGAIN, i.e. is up).
  explicit FramedLink(SerialPort port);

  // Encodes into the TX ring (whole frames only) and writes what the fd takes. Returns false if
  // the frame was dropped: link down, ring full, invalid frame (all counted). RT-safe.
  bool send(const Frame& f) noexcept override;
  // The same for bytes already framed (or not: fault injection). Counted as one frame queued;
  // kMinEncodedFrameSize..kTxBufferBytes bytes, else refused (tx_invalid).
  bool send_bytes(std::span<const uint8_t> bytes) noexcept override;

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

  // DutLink: poll() with the read time as the receive timestamp. RT-safe.
  std::size_t receive(FrameHandler& handler) noexcept override;

  LinkState state() const noexcept override { return state_; }
  const LinkStats& stats() const noexcept override { return stats_; }
  std::string_view name() const noexcept override { return port_.path(); }
  // TX bytes queued but not yet written to the fd.
  std::size_t tx_pending_bytes() const noexcept {
    return static_cast<std::size_t>(tx_head_ - tx_tail_);
  }
  SerialPort& port() noexcept { return port_; }

 private:
  // As many entries as the smallest frames that fit the TX ring, rounded up to a power of 2.
  static constexpr std::size_t kMaxPendingFrames =
      std::bit_ceil(kTxBufferBytes / kMinEncodedFrameSize);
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
