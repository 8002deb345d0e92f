#include "hil/rt/rt_log.hpp"

#include "hil/rt/clock.hpp"

namespace hil::rt {

int64_t RtLog::now_ns() noexcept {
  return monotonic_ns();
}

}  // namespace hil::rt
