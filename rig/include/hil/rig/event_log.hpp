#pragma once
// The rig events kept for the final report, in bounded memory: the first kKeep events of the run,
// the last kKeep (a ring), and a count per kind of all of them. A long run on a loaded machine
// produces thousands of dut_silent/dut_back events per hour; keeping every one grew the rig's
// RSS with the run (issue 7). Everything is allocated up front: add() never allocates.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hil/rig/rig_event.hpp"

namespace hil::rig {

class RigEventLog {
 public:
  static constexpr std::size_t kKeep = 64;
  static constexpr std::size_t kKinds = static_cast<std::size_t>(RigEventKind::kFaultEnd) + 1;

  void add(const RigEvent& e) noexcept;

  uint64_t total() const noexcept { return total_; }
  uint64_t count(RigEventKind kind) const noexcept {
    return counts_[static_cast<std::size_t>(kind)];
  }
  // Events neither among the first nor the last kKeep.
  uint64_t dropped() const noexcept { return total_ > 2 * kKeep ? total_ - 2 * kKeep : 0; }
  // The kept events in the order they happened (first kKeep, then the last kKeep).
  std::vector<RigEvent> kept() const;

 private:
  std::array<RigEvent, kKeep> first_{};
  std::array<RigEvent, kKeep> last_{};  // ring: event number n (0-based, >= kKeep) at n % kKeep
  std::array<uint64_t, kKinds> counts_{};
  uint64_t total_ = 0;
};

}  // namespace hil::rig
