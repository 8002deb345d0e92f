// hil-soak report's parser of hil-monitor's per-second lines (parse_monitor_line): any line.
// It returns false for what is not such a line; anything thrown is a finding.
#include <string>

#include "fuzz_support.hpp"
#include "hil/soak/soak_record.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string line(hil::fuzz::as_text(data, size));
  std::string rig;
  hil::soak::MonitorSecond s;
  (void)hil::soak::parse_monitor_line(line, rig, s);
  return 0;
}
