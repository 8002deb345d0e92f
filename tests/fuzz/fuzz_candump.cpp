// candump-format log lines (CanFrameLog::parse_line, which hil-can-check reads logs with): any
// text, line by line. Properties: never crashes; a line it accepts, written again by
// CanFrameLog::format_line, parses to the same record and interface.
#include <algorithm>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "hil/link/can_frame_log.hpp"

namespace {

bool same(const hil::link::CanLogRecord& a, const hil::link::CanLogRecord& b) {
  return a.realtime_ns == b.realtime_ns && a.can_id == b.can_id && a.len == b.len && a.fd == b.fd &&
         a.fd_flags == b.fd_flags &&
         std::equal(a.data.begin(), a.data.begin() + a.len, b.data.begin());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  std::string_view rest = hil::fuzz::as_text(data, size);
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    const std::string_view line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    std::string iface;
    const auto r = hil::link::CanFrameLog::parse_line(line, &iface);
    if (!r) continue;
    const std::string again = hil::link::CanFrameLog::format_line(*r, iface);
    std::string iface2;
    const auto r2 = hil::link::CanFrameLog::parse_line(again, &iface2);
    if (!r2 || !same(*r, *r2) || iface != iface2) {
      hil::fuzz::finding("candump line '" + std::string(line) + "' rewritten as '" + again +
                         "' reads back differently");
    }
  }
  return 0;
}
