#pragma once
// Things that happen on the loop thread and must reach a human: they leave the loop as plain
// records through a lock-free queue; the event thread logs them and keeps them for the report.
#include <cstdint>

namespace hil::rig {

enum class RigEventKind : uint8_t {
  kPlantStarted,   // plant integration began (first DUT answer, or the wait timed out)
  kDutFirstFrame,  // first actuator frame of the run
  kDutSilent,      // no actuator frame for longer than the DUT timeout
  kDutBack,        // actuator frames again after kDutSilent
  kLinkDown,       // the transport hung up (far side closed the tty)
  kLinkUp,         // the transport works again
  kDutWaitTimedOut,
};

struct RigEvent {
  RigEventKind kind{};
  int64_t time_ns = 0;    // CLOCK_MONOTONIC
  double sim_time_s = 0;  // plant time when it happened
  int64_t value = 0;      // kind-specific: silence duration in ns for kDutSilent/kDutBack
};

const char* to_string(RigEventKind kind);

}  // namespace hil::rig
