// hil-monitor's deadline checks on statistics samples as they come over DDS: every field is
// untrusted (any rig name bytes, any counter, any time). The input is a sequence of timing and
// link samples; the checker judges them and its report must serialise (nothing thrown, UBSan
// checks the arithmetic).
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <string>

#include "hil/monitor/deadline_checks.hpp"
#include "hil/monitor/rig_topics.hpp"

namespace {

using hil::monitor::ChecksConfig;

ChecksConfig all_checks(FuzzedDataProvider& in) {
  ChecksConfig c;
  c.grace_s = in.ConsumeIntegralInRange<int>(0, 3);
  c.max_overruns_per_s = in.ConsumeIntegralInRange<uint64_t>(0, 100);
  c.dut_response = ChecksConfig::DutResponse{in.PickValueInArray({"p50", "p99", "max"}), 2.0};
  c.dut_period = ChecksConfig::DutPeriod{5.0, 0.5, 1.5};
  c.frame_loss = ChecksConfig::FrameLoss{0.01, in.ConsumeIntegralInRange<uint64_t>(0, 200)};
  return c;
}

template <class S>
void fill_name(FuzzedDataProvider& in, S& s) {
  const std::string name = in.ConsumeBytesAsString(in.ConsumeIntegralInRange<std::size_t>(0, 40));
  hil::monitor::set_fixed(s.rig_name, name);
  // Sometimes every byte non-zero: no terminator inside the array.
  if (in.ConsumeBool()) s.rig_name.fill('\xCA');
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  hil::monitor::DeadlineChecker checker(all_checks(in));
  while (in.remaining_bytes() > 0) {
    if (in.ConsumeBool()) {
      hil::monitor::TimingStatisticsSample s;
      fill_name(in, s);
      s.rig_time_ns = in.ConsumeIntegral<int64_t>();
      s.interval_ns = in.ConsumeIntegral<int64_t>();
      s.overruns_interval = in.ConsumeIntegral<uint64_t>();
      s.wakeup_max_ns = in.ConsumeIntegral<int64_t>();
      (void)checker.on_timing(s);
    } else {
      hil::monitor::LinkStatisticsSample s;
      fill_name(in, s);
      s.rig_time_ns = in.ConsumeIntegral<int64_t>();
      s.interval_ns = in.ConsumeIntegral<int64_t>();
      s.actuator_frames = in.ConsumeIntegral<uint64_t>();
      s.actuator_frames_interval = in.ConsumeIntegral<uint64_t>();
      s.actuator_lost_interval = in.ConsumeIntegral<uint64_t>();
      s.frames_bad_interval = in.ConsumeIntegral<uint64_t>();
      s.dut_latency_count = in.ConsumeIntegral<uint64_t>();
      s.dut_latency_p50_ns = in.ConsumeIntegral<int64_t>();
      s.dut_latency_p99_ns = in.ConsumeIntegral<int64_t>();
      s.dut_latency_max_ns = in.ConsumeIntegral<int64_t>();
      s.dut_period_count = in.ConsumeIntegral<uint64_t>();
      s.dut_period_p01_ns = in.ConsumeIntegral<int64_t>();
      s.dut_period_p99_ns = in.ConsumeIntegral<int64_t>();
      s.dut_period_max_ns = in.ConsumeIntegral<int64_t>();
      s.dut_alive = in.ConsumeBool();
      s.link_up = in.ConsumeBool();
      (void)checker.on_link(s);
    }
  }
  (void)checker.report_json().dump();  // throws json type_error 316 on invalid UTF-8
  (void)checker.report_text();
  return 0;
}
