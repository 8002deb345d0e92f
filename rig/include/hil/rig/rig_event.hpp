#pragma once
// Things that happen on the loop thread and must reach a human: they leave the loop as plain
// records through a lock-free queue; the event thread logs them and keeps them for the report.
#include <cstdint>
#include <string>

namespace hil::rig {

enum class RigEventKind : uint8_t {
  kPlantStarted,   // plant integration began (first DUT answer, or the wait timed out)
  kDutFirstFrame,  // first actuator frame of the run
  kDutSilent,      // no actuator frame for longer than the DUT timeout
  kDutBack,        // actuator frames again after kDutSilent
  kLinkDown,       // the transport hung up (far side closed the tty)
  kLinkUp,         // the transport works again
  kDutWaitTimedOut,
  // The DUT's heartbeat declares another plant or port table: its actuator frames are refused.
  // value: (declared plant id << 32) | declared port-table hash.
  kDutWrongPlant,
  // A heartbeat with the rig's own role (0): the link is looped back (the rig hears itself) or
  // wired to another rig. One event per episode (again after 1 s without such heartbeats).
  // value: that heartbeat's uptime in ns.
  kLinkLoopedBack,
  // The DUT's uptime sequence broke and the old one did not go on: the DUT restarted (uptime
  // backwards) or was replaced. value: (uptime the old sequence was expected at, ms << 32) |
  // the new sequence's first uptime, ms.
  kDutRestarted,
  // Two DUT uptime sequences interleave: two DUTs (e.g. two firmware processes) on one link. One
  // event per episode. value: (uptime of the first, ms << 32) | uptime of the second, ms.
  kDutSecondPeer,
  // A scenario's timeline event (FaultTimeline) began / ended at this plant step.
  // value: (FaultKind << 32) | the event's index in the scenario.
  kFaultStart,
  kFaultEnd,
};

struct RigEvent {
  RigEventKind kind{};
  int64_t time_ns = 0;    // CLOCK_MONOTONIC
  double sim_time_s = 0;  // plant time when it happened
  int64_t value = 0;      // kind-specific: silence in ns (kDutSilent/kDutBack), the others above
};

// Two 32-bit numbers in one event value (kDutWrongPlant, kDutRestarted, kDutSecondPeer, kFault*):
// the queue's record stays one fixed size.
struct ValueHalves {
  uint32_t hi = 0;
  uint32_t lo = 0;
};
constexpr int64_t pack_value(uint32_t hi, uint32_t lo) noexcept {
  return static_cast<int64_t>((uint64_t{hi} << 32) | lo);
}
constexpr ValueHalves unpack_value(int64_t value) noexcept {
  const auto v = static_cast<uint64_t>(value);
  return {static_cast<uint32_t>(v >> 32), static_cast<uint32_t>(v)};
}

const char* to_string(RigEventKind kind);
// One line for logs and the hil_events topic, e.g. "dut_silent at t_sim=1.000 s (silent for
// 52.0 ms)".
std::string describe(const RigEvent& event);

}  // namespace hil::rig
