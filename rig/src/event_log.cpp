#include "hil/rig/event_log.hpp"

#include <algorithm>

namespace hil::rig {

void RigEventLog::add(const RigEvent& e) noexcept {
  const auto kind = static_cast<std::size_t>(e.kind);
  if (kind < kKinds) ++counts_[kind];
  if (total_ < kKeep) {
    first_[total_] = e;
  } else {
    last_[total_ % kKeep] = e;
  }
  ++total_;
}

std::vector<RigEvent> RigEventLog::kept() const {
  std::vector<RigEvent> out;
  const auto n_first = static_cast<std::size_t>(std::min<uint64_t>(total_, kKeep));
  out.reserve(n_first + kKeep);
  out.insert(out.end(), first_.begin(), first_.begin() + static_cast<std::ptrdiff_t>(n_first));
  if (total_ <= kKeep) return out;
  const uint64_t later = total_ - kKeep;  // events after the first kKeep
  const uint64_t n_last = std::min<uint64_t>(later, kKeep);
  for (uint64_t n = total_ - n_last; n < total_; ++n) out.push_back(last_[n % kKeep]);
  return out;
}

}  // namespace hil::rig
