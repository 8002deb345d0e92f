#pragma once
// The non-RT side of RtLog: formats records with spdlog. Repeats of the same format string are
// rate limited: at most `burst` per `window_s`; the rest are counted and summarised when the
// window ends ("... repeated N more times").
#include <cstdint>
#include <string>
#include <unordered_map>

#include "hil/rt/rt_log.hpp"

namespace hil::rt {

class RtLogDrain {
 public:
  explicit RtLogDrain(RtLog& log, uint32_t burst = 5, double window_s = 1.0);
  // Formats everything queued; returns records taken. Call from one non-RT thread.
  std::size_t drain();
  // Prints the pending "repeated N more times" summaries (at shutdown).
  void flush();
  uint64_t printed() const { return printed_; }
  uint64_t suppressed() const { return suppressed_; }
  static std::string format(const LogRecord& r);

 private:
  struct Window {
    int64_t start_ns = 0;
    uint32_t count = 0;
    uint64_t suppressed = 0;
    LogLevel level = LogLevel::kInfo;
  };
  RtLog& log_;
  uint32_t burst_;
  int64_t window_ns_;
  std::unordered_map<const char*, Window> windows_;
  uint64_t printed_ = 0, suppressed_ = 0;
};

}  // namespace hil::rt
