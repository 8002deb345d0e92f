#include "hil/rig/rig_event.hpp"

#include <fmt/format.h>

#include "hil/rig/fault_timeline.hpp"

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
    case RigEventKind::kLinkLoopedBack:
      return "link_looped_back";
    case RigEventKind::kDutRestarted:
      return "dut_restarted";
    case RigEventKind::kDutSecondPeer:
      return "dut_second_peer";
    case RigEventKind::kFaultStart:
      return "fault_start";
    case RigEventKind::kFaultEnd:
      return "fault_end";
  }
  return "unknown";
}

std::string describe(const RigEvent& ev) {
  std::string s = fmt::format("{} at t_sim={:.3f} s", to_string(ev.kind), ev.sim_time_s);
  if (ev.kind == RigEventKind::kDutSilent || ev.kind == RigEventKind::kDutBack) {
    s += fmt::format(" (silent for {:.1f} ms)", static_cast<double>(ev.value) / 1e6);
  } else if (ev.kind == RigEventKind::kDutWrongPlant) {
    const ValueHalves v = unpack_value(ev.value);
    s += fmt::format(
        ": the DUT declares plant id {} with port table {:#010x}, not this rig's plant; its "
        "actuator frames are refused (docs/protocol.md, heartbeat)",
        v.hi, v.lo);
  } else if (ev.kind == RigEventKind::kLinkLoopedBack) {
    s += fmt::format(
        ": a heartbeat with the rig's own role (uptime {:.3f} s): the link is looped back (the rig "
        "hears itself) or wired to another rig; the run fails (docs/protocol.md, heartbeat)",
        static_cast<double>(ev.value) / 1e9);
  } else if (ev.kind == RigEventKind::kDutRestarted) {
    const ValueHalves ms = unpack_value(ev.value);
    s += fmt::format(
        ": the DUT's uptime went from {:.3f} s (expected) to {:.3f} s and the old uptime sequence "
        "did not go on: the DUT restarted or was replaced",
        ms.hi / 1e3, ms.lo / 1e3);
  } else if (ev.kind == RigEventKind::kDutSecondPeer) {
    const ValueHalves ms = unpack_value(ev.value);
    s += fmt::format(
        ": two interleaved DUT uptime sequences (at {:.3f} s and {:.3f} s): two DUTs on one link; "
        "the run fails (docs/protocol.md, heartbeat)",
        ms.hi / 1e3, ms.lo / 1e3);
  } else if (ev.kind == RigEventKind::kFaultStart || ev.kind == RigEventKind::kFaultEnd) {
    const ValueHalves v = unpack_value(ev.value);
    s += fmt::format(": {} (scenario event {})", to_string(static_cast<FaultKind>(v.hi)), v.lo);
  }
  return s;
}

}  // namespace hil::rig
