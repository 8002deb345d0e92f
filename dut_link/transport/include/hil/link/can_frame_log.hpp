#pragma once
// candump-format log (`(sec.usec) can0 123#DEADBEEF`, `123##1<data>` for CAN FD) of every CAN
// message a CanLink sends and receives. The loop thread only copies a record into a lock-free
// queue (push, RT-safe); a writer thread formats and writes the file. The file is readable by
// canplayer and python-can (can.CanutilsLogReader).
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "hil/rt/spsc_queue.hpp"

namespace hil::link {

struct CanLogRecord {
  int64_t realtime_ns = 0;  // CLOCK_REALTIME (the kernel receive timestamp for received ones)
  uint32_t can_id = 0;      // SocketCAN can_id, flags included (CAN_EFF_FLAG, CAN_ERR_FLAG, ...)
  uint8_t len = 0;
  uint8_t fd_flags = 0;  // CANFD_BRS / CANFD_ESI
  bool fd = false;
  bool tx = false;  // sent by this process (candump shows no direction; kept for tools)
  std::array<uint8_t, 64> data{};
};

class CanFrameLog {
 public:
  static constexpr std::size_t kQueueCapacity = 16384;

  // Opens (truncates) `path` and starts the writer thread. `iface` goes into every line.
  // Throws std::runtime_error naming the file if it cannot be opened.
  CanFrameLog(const std::string& path, std::string iface);
  ~CanFrameLog();
  CanFrameLog(const CanFrameLog&) = delete;
  CanFrameLog& operator=(const CanFrameLog&) = delete;

  // Queues one record; false (counted in drops()) when the queue is full. RT-safe.
  bool push(const CanLogRecord& r) noexcept { return queue_.try_push(r); }

  // Writes everything queued, stops the writer and closes the file. Idempotent.
  void close();

  uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  uint64_t drops() const noexcept { return queue_.drops(); }
  const std::string& path() const noexcept { return path_; }

  // One candump -l line without the newline, e.g. "(1700000000.123456) can0 123#DEADBEEF".
  static std::string format_line(const CanLogRecord& r, std::string_view iface);
  // The inverse, for the files this writes (and candump -l's): nullopt for anything else
  // (malformed timestamp, ID or data, odd hex digits, more than 8 / 64 data bytes, an interface
  // name outside 1..15 characters). realtime_ns to the microsecond; tx is false (not in the file);
  // 8-digit IDs come back with CAN_EFF_FLAG, or as error frames when they carry CAN_ERR_FLAG.
  // `iface`, if given, receives the interface name.
  static std::optional<CanLogRecord> parse_line(std::string_view line,
                                                std::string* iface = nullptr);

 private:
  void run();
  bool drain();

  std::string path_;
  std::string iface_;
  std::FILE* file_ = nullptr;
  rt::SpscQueue<CanLogRecord, kQueueCapacity> queue_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> written_{0};
  std::thread writer_;
};

}  // namespace hil::link
