#include "hil/link/can_frame_log.hpp"

#include <linux/can.h>
#include <net/if.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <limits>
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

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// Exactly `digits` hex digits at the front of `s`, consumed.
bool take_hex(std::string_view& s, std::size_t digits, uint32_t& out) {
  if (s.size() < digits) return false;
  uint32_t v = 0;
  for (std::size_t i = 0; i < digits; ++i) {
    const int d = hex_digit(s[i]);
    if (d < 0) return false;
    v = v << 4 | static_cast<uint32_t>(d);
  }
  out = v;
  s.remove_prefix(digits);
  return true;
}

// 1..max_digits decimal digits, consumed.
bool take_decimal(std::string_view& s, std::size_t max_digits, int64_t& out) {
  std::size_t n = 0;
  int64_t v = 0;
  while (n < s.size() && s[n] >= '0' && s[n] <= '9') {
    if (++n > max_digits) return false;
    v = v * 10 + (s[n - 1] - '0');
  }
  if (n == 0) return false;
  out = v;
  s.remove_prefix(n);
  return true;
}

}  // namespace

std::optional<CanLogRecord> CanFrameLog::parse_line(std::string_view s, std::string* iface) {
  CanLogRecord r;
  // "(sec.usec) ": seconds as far as int64 ns reach (the year 2262).
  int64_t sec = 0, usec = 0;
  if (s.empty() || s[0] != '(') return std::nullopt;
  s.remove_prefix(1);
  // (found by fuzz_candump: 10 digits alone overflowed int64 ns past 9223372035 s)
  constexpr int64_t kMaxSec = std::numeric_limits<int64_t>::max() / 1'000'000'000 - 1;
  if (!take_decimal(s, 10, sec) || sec > kMaxSec || s.empty() || s[0] != '.') return std::nullopt;
  s.remove_prefix(1);
  const std::size_t usec_digits = s.size();
  if (!take_decimal(s, 6, usec) || usec_digits - s.size() != 6) return std::nullopt;
  if (s.size() < 2 || s[0] != ')' || s[1] != ' ') return std::nullopt;
  s.remove_prefix(2);
  r.realtime_ns = sec * 1'000'000'000 + usec * 1000;
  const std::size_t space = s.find(' ');
  if (space == 0 || space == std::string_view::npos || space >= IFNAMSIZ) return std::nullopt;
  if (iface != nullptr) iface->assign(s.substr(0, space));
  s.remove_prefix(space + 1);
  const std::size_t hash = s.find('#');
  uint32_t id = 0;
  if (hash == 3) {
    if (!take_hex(s, 3, id) || id > CAN_SFF_MASK) return std::nullopt;
    r.can_id = id;
  } else if (hash == 8) {
    if (!take_hex(s, 8, id) || id > (CAN_ERR_MASK | CAN_ERR_FLAG)) return std::nullopt;
    r.can_id = (id & CAN_ERR_FLAG) != 0 ? id : id | CAN_EFF_FLAG;
  } else {
    return std::nullopt;
  }
  s.remove_prefix(1);  // '#'
  std::size_t max_len = 8;
  if (!s.empty() && s[0] == '#') {
    uint32_t flags = 0;
    s.remove_prefix(1);
    if (!take_hex(s, 1, flags)) return std::nullopt;
    r.fd = true;
    r.fd_flags = static_cast<uint8_t>(flags);
    max_len = 64;
  } else if (s == "R") {
    r.can_id |= CAN_RTR_FLAG;
    return r;
  }
  if (s.size() % 2 != 0 || s.size() / 2 > max_len) return std::nullopt;
  r.len = static_cast<uint8_t>(s.size() / 2);
  for (std::size_t i = 0; i < r.len; ++i) {
    uint32_t byte = 0;
    if (!take_hex(s, 2, byte)) return std::nullopt;
    r.data[i] = static_cast<uint8_t>(byte);
  }
  return r;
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
