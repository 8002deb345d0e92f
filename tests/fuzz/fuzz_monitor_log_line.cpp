// hil-soak report's parser of hil-monitor's per-second lines (parse_monitor_line): any line.
// It returns false for what is not such a line and throws SoakFieldError (naming the field) for a
// malformed value in one; anything else thrown is a finding.
#include <exception>
#include <string>
#include <typeinfo>

#include "fuzz_support.hpp"
#include "hil/soak/soak_record.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string line(hil::fuzz::as_text(data, size));
  std::string rig;
  hil::soak::MonitorSecond s;
  try {
    (void)hil::soak::parse_monitor_line(line, rig, s);
  } catch (const hil::soak::SoakFieldError&) {
    // the documented outcome
  } catch (const std::exception& e) {
    hil::fuzz::finding(std::string("not a SoakFieldError: ") + typeid(e).name() + ": " + e.what());
  }
  return 0;
}
