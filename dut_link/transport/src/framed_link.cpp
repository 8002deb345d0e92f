#include "hil/link/framed_link.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

#include "hil/rt/clock.hpp"

namespace hil::link {
namespace {

using rt::monotonic_ns;

constexpr uint64_t kTxMask = FramedLink::kTxBufferBytes - 1;

}  // namespace

FramedLink::FramedLink(SerialPort port) : port_(std::move(port)) {
  if (!port_.is_open()) {
    state_ = LinkState::kDown;
    last_reopen_attempt_ns_ = monotonic_ns();
  }
}

bool FramedLink::send(const Frame& f) noexcept {
  std::array<uint8_t, kMaxEncodedFrameSize> encoded;
  const std::size_t size = encode_frame(f, encoded);
  if (size == 0) {
    ++stats_.tx_invalid;
    return false;
  }
  return send_bytes(std::span<const uint8_t>(encoded.data(), size));
}

bool FramedLink::send_bytes(std::span<const uint8_t> bytes) noexcept {
  const std::size_t size = bytes.size();
  // At least the smallest frame's size: the frame-end ring is sized for that many frames.
  if (size < kMinEncodedFrameSize || size > kTxBufferBytes) {
    ++stats_.tx_invalid;
    return false;
  }
  if (state_ == LinkState::kDown) {
    ++stats_.tx_dropped;
    return false;
  }
  if (kTxBufferBytes - tx_pending_bytes() < size) {
    flush();
    if (state_ == LinkState::kDown || kTxBufferBytes - tx_pending_bytes() < size) {
      ++stats_.tx_dropped;
      return false;
    }
  }
  // Copy in at most two pieces (the ring may wrap).
  const std::size_t start = static_cast<std::size_t>(tx_head_ & kTxMask);
  const std::size_t first = std::min(size, kTxBufferBytes - start);
  std::memcpy(tx_.data() + start, bytes.data(), first);
  std::memcpy(tx_.data(), bytes.data() + first, size - first);
  tx_head_ += size;
  frame_ends_[frames_queued_ & (kMaxPendingFrames - 1)] = tx_head_;
  ++frames_queued_;
  flush();
  return state_ == LinkState::kUp;
}

void FramedLink::flush() noexcept {
  // Two writes cover the ring even when it wraps; a short write means the fd is full.
  for (int i = 0; i < 2 && state_ == LinkState::kUp && tx_head_ != tx_tail_; ++i) {
    const std::size_t start = static_cast<std::size_t>(tx_tail_ & kTxMask);
    const std::size_t contiguous = std::min(tx_pending_bytes(), kTxBufferBytes - start);
    ++stats_.write_calls;
    const IoResult r = port_.write_some(std::span<const uint8_t>(tx_.data() + start, contiguous));
    if (r.status == IoStatus::kOk) {
      tx_tail_ += r.bytes;
      stats_.bytes_sent += r.bytes;
      retire_written_frames();
      if (r.bytes < contiguous) break;
    } else if (r.status == IoStatus::kHangup) {
      on_hangup();
    } else {
      if (r.status == IoStatus::kError) ++stats_.io_errors;
      break;
    }
  }
}

void FramedLink::retire_written_frames() noexcept {
  while (frames_retired_ != frames_queued_ &&
         frame_ends_[frames_retired_ & (kMaxPendingFrames - 1)] <= tx_tail_) {
    ++frames_retired_;
    ++stats_.frames_sent;
  }
}

IoResult FramedLink::read_once(std::span<uint8_t> buf) noexcept {
  ++stats_.read_calls;
  const IoResult r = port_.read_some(buf);
  if (r.status == IoStatus::kOk || r.status == IoStatus::kWouldBlock) {
    if (state_ == LinkState::kDown) {
      state_ = LinkState::kUp;
      ++stats_.reconnects;
    }
    stats_.bytes_received += r.bytes;
  } else if (r.status == IoStatus::kHangup) {
    if (state_ == LinkState::kUp) {
      on_hangup();
    } else if (!port_.is_pty_master()) {
      port_.close();  // reopened but still dead: wait for the next reopen slot
    }
  } else {
    ++stats_.io_errors;
  }
  return r;
}

bool FramedLink::prepare_recovery() noexcept {
  if (port_.is_open()) return true;
  if (port_.is_pty_master()) return false;  // a closed master cannot come back
  const int64_t now = monotonic_ns();
  if (now - last_reopen_attempt_ns_ < kReopenInterval_ns) return false;
  last_reopen_attempt_ns_ = now;
  ++stats_.reopen_attempts;
  return port_.reopen();
}

void FramedLink::on_hangup() noexcept {
  ++stats_.hangups;
  state_ = LinkState::kDown;
  decoder_.reset();
  // Queued frames (a partly written one included) are lost; the far side resyncs on 0x00.
  stats_.tx_dropped += frames_queued_ - frames_retired_;
  frames_retired_ = frames_queued_;
  tx_tail_ = tx_head_;
  if (!port_.is_pty_master()) {
    port_.close();
    last_reopen_attempt_ns_ = monotonic_ns();
  }
}

std::size_t FramedLink::receive(FrameHandler& handler) noexcept {
  int64_t rx_time_ns = 0;
  bool stamped = false;
  return poll([&](const Frame& frame) {
    // One timestamp per receive() call: the frames of one call were read together.
    if (!stamped) {
      rx_time_ns = monotonic_ns();
      stamped = true;
    }
    handler.on_frame(frame, rx_time_ns);
  });
}

}  // namespace hil::link
