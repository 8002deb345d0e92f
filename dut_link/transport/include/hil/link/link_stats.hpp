#pragma once
// Statistics and state common to every DUT link transport.
#include <cstdint>

#include "hil/link/frame_codec.hpp"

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

}  // namespace hil::link
