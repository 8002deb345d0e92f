#pragma once
// Logging from the real-time thread without formatting, allocation or locks: the loop pushes a
// fixed-size record (a static format string and up to four numbers) into a lock-free queue; a
// non-RT thread formats it with spdlog (RtLogDrain). A full queue drops the record and counts it:
// the loop never waits for the logger.
#include <array>
#include <cstdint>
#include <type_traits>

#include "hil/rt/spsc_queue.hpp"

namespace hil::rt {

enum class LogLevel : uint8_t { kDebug, kInfo, kWarn, kError };

struct LogArg {
  enum class Kind : uint8_t { kNone, kInt, kUint, kDouble } kind = Kind::kNone;
  union {
    int64_t i;
    uint64_t u;
    double d;
  };
  LogArg() : i(0) {}
  template <class T>
  static LogArg of(T v) noexcept {
    LogArg a;
    if constexpr (std::is_floating_point_v<T>) {
      a.kind = Kind::kDouble;
      a.d = static_cast<double>(v);
    } else if constexpr (std::is_signed_v<T>) {
      a.kind = Kind::kInt;
      a.i = static_cast<int64_t>(v);
    } else {
      a.kind = Kind::kUint;
      a.u = static_cast<uint64_t>(v);
    }
    return a;
  }
};

struct LogRecord {
  int64_t time_ns = 0;
  LogLevel level = LogLevel::kInfo;
  const char* format = "";  // must be a string literal (static storage): only the pointer travels
  uint8_t arg_count = 0;
  std::array<LogArg, 4> args{};
};

class RtLog {
 public:
  using Queue = SpscQueue<LogRecord, 1024>;

  // RT-safe. Arguments: integers or floating point, at most four. False if the queue was full.
  template <class... Args>
  bool log(LogLevel level, const char* format, Args... args) noexcept {
    static_assert(sizeof...(Args) <= 4, "at most four arguments");
    static_assert((std::is_arithmetic_v<Args> && ...), "numbers only: formatting happens later");
    LogRecord r;
    r.time_ns = now_ns();
    r.level = level;
    r.format = format;
    r.arg_count = static_cast<uint8_t>(sizeof...(Args));
    std::size_t i = 0;
    ((r.args[i++] = LogArg::of(args)), ...);
    return queue_.try_push(r);
  }

  Queue& queue() noexcept { return queue_; }
  uint64_t drops() const noexcept { return queue_.drops(); }

 private:
  static int64_t now_ns() noexcept;
  Queue queue_;
};

}  // namespace hil::rt
