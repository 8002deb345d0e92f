#include "hil/rig/rig_event.hpp"

#include <fmt/format.h>

namespace hil::rig {

const char* to_string(RigEventKind kind) {
  switch (kind) {
    case RigEventKind::kPlantStarted:
      return "plant_started";
    case RigEventKind::kDutFirstFrame:
      return "dut_first_frame";
    case RigEventKind::kDutSilent:
      return "dut_silent";
    case RigEventKind::kDutBack:
      return "dut_back";
    case RigEventKind::kLinkDown:
      return "link_down";
    case RigEventKind::kLinkUp:
      return "link_up";
    case RigEventKind::kDutWaitTimedOut:
      return "dut_wait_timed_out";
    case RigEventKind::kDutWrongPlant:
      return "dut_wrong_plant";
  }
  return "unknown";
}

std::string describe(const RigEvent& ev) {
  std::string s = fmt::format("{} at t_sim={:.3f} s", to_string(ev.kind), ev.sim_time_s);
  if (ev.kind == RigEventKind::kDutSilent || ev.kind == RigEventKind::kDutBack) {
    s += fmt::format(" (silent for {:.1f} ms)", static_cast<double>(ev.value) / 1e6);
  } else if (ev.kind == RigEventKind::kDutWrongPlant) {
    const auto v = static_cast<uint64_t>(ev.value);
    s += fmt::format(
        ": the DUT declares plant id {} with port table {:#010x}, not this rig's plant; its "
        "actuator frames are refused (docs/protocol.md, heartbeat)",
        v >> 32, static_cast<uint32_t>(v));
  }
  return s;
}

}  // namespace hil::rig
