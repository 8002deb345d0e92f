#include "hil/rt/rt_log_drain.hpp"

#include <fmt/args.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "hil/rt/clock.hpp"

namespace hil::rt {
namespace {

spdlog::level::level_enum to_spdlog(LogLevel l) {
  switch (l) {
    case LogLevel::kDebug:
      return spdlog::level::debug;
    case LogLevel::kInfo:
      return spdlog::level::info;
    case LogLevel::kWarn:
      return spdlog::level::warn;
    case LogLevel::kError:
      break;
  }
  return spdlog::level::err;
}

}  // namespace

RtLogDrain::RtLogDrain(RtLog& log, uint32_t burst, double window_s)
    : log_(log), burst_(burst), window_ns_(static_cast<int64_t>(window_s * 1e9)) {}

std::string RtLogDrain::format(const LogRecord& r) {
  fmt::dynamic_format_arg_store<fmt::format_context> store;
  for (std::size_t i = 0; i < r.arg_count; ++i) {
    const LogArg& a = r.args[i];
    switch (a.kind) {
      case LogArg::Kind::kInt:
        store.push_back(a.i);
        break;
      case LogArg::Kind::kUint:
        store.push_back(a.u);
        break;
      case LogArg::Kind::kDouble:
        store.push_back(a.d);
        break;
      case LogArg::Kind::kNone:
        break;
    }
  }
  try {
    return fmt::vformat(r.format, store);
  } catch (const fmt::format_error& e) {
    return std::string(r.format) + " [bad log format: " + e.what() + "]";
  }
}

std::size_t RtLogDrain::drain() {
  std::size_t taken = 0;
  LogRecord r;
  while (log_.queue().try_pop(r)) {
    ++taken;
    Window& w = windows_[r.format];
    if (r.time_ns - w.start_ns >= window_ns_) {
      if (w.suppressed > 0) {
        spdlog::log(to_spdlog(w.level), "rt: \"{}\" repeated {} more times", r.format,
                    w.suppressed);
      }
      w = Window{r.time_ns, 0, 0, r.level};
    }
    if (w.count < burst_) {
      ++w.count;
      ++printed_;
      spdlog::log(to_spdlog(r.level), "rt: {}", format(r));
    } else {
      ++w.suppressed;
      ++suppressed_;
    }
  }
  // Summaries of windows that ended with nothing after them.
  const int64_t now = monotonic_ns();
  for (auto& [format, w] : windows_) {
    if (w.suppressed > 0 && now - w.start_ns >= window_ns_) {
      spdlog::log(to_spdlog(w.level), "rt: \"{}\" repeated {} more times", format, w.suppressed);
      w.suppressed = 0;
    }
  }
  return taken;
}

void RtLogDrain::flush() {
  for (auto& [format, w] : windows_) {
    if (w.suppressed > 0) {
      spdlog::log(to_spdlog(w.level), "rt: \"{}\" repeated {} more times", format, w.suppressed);
      w.suppressed = 0;
    }
  }
}

}  // namespace hil::rt
