#include "hil/link/can_frame_log.hpp"

#include <linux/can.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace hil::link {

CanFrameLog::CanFrameLog(const std::string& path, std::string iface)
    : path_(path), iface_(std::move(iface)) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("--can-log " + path +
                             ": cannot open for writing: " + std::strerror(errno));
  }
  writer_ = std::thread([this] { run(); });
}

CanFrameLog::~CanFrameLog() {
  close();
}

void CanFrameLog::close() {
  if (writer_.joinable()) {
    stop_.store(true, std::memory_order_release);
    writer_.join();
  }
  if (file_ != nullptr) {
    drain();
    std::fclose(file_);
    file_ = nullptr;
  }
}

std::string CanFrameLog::format_line(const CanLogRecord& r, std::string_view iface) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const int64_t sec = r.realtime_ns / 1'000'000'000;
  const int64_t usec = (r.realtime_ns % 1'000'000'000) / 1000;
  char head[64];
  std::snprintf(head, sizeof head, "(%010lld.%06lld) ", static_cast<long long>(sec),
                static_cast<long long>(usec));
  std::string line = head;
  line += iface;
  line += ' ';
  char id[16];
  // candump: 3 hex digits for standard IDs, 8 for extended IDs and error frames (with flags).
  if ((r.can_id & (CAN_ERR_FLAG | CAN_EFF_FLAG)) != 0) {
    std::snprintf(id, sizeof id, "%08X", r.can_id & (CAN_ERR_MASK | CAN_ERR_FLAG));
  } else {
    std::snprintf(id, sizeof id, "%03X", r.can_id & CAN_SFF_MASK);
  }
  line += id;
  line += '#';
  if (r.fd) {
    line += '#';
    line += kHex[r.fd_flags & 0xF];
  } else if ((r.can_id & CAN_RTR_FLAG) != 0) {
    line += 'R';
    return line;
  }
  for (std::size_t i = 0; i < r.len && i < r.data.size(); ++i) {
    line += kHex[r.data[i] >> 4];
    line += kHex[r.data[i] & 0xF];
  }
  return line;
}

bool CanFrameLog::drain() {
  bool any = false;
  CanLogRecord r;
  while (queue_.try_pop(r)) {
    const std::string line = format_line(r, iface_);
    std::fputs(line.c_str(), file_);
    std::fputc('\n', file_);
    written_.fetch_add(1, std::memory_order_relaxed);
    any = true;
  }
  return any;
}

void CanFrameLog::run() {
  while (!stop_.load(std::memory_order_acquire)) {
    if (!drain()) {
      std::fflush(file_);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  drain();
  std::fflush(file_);
}

}  // namespace hil::link
