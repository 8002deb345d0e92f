#include "hil/rig/rig_event.hpp"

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
  }
  return "unknown";
}

}  // namespace hil::rig
