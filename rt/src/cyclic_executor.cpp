#include "hil/rt/cyclic_executor.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "hil/rt/clock.hpp"

namespace hil::rt {

std::size_t CyclicExecutor::add(const TaskInfo& info, TaskFn fn) {
  if (count_ == kMaxTasks) {
    throw std::invalid_argument("cyclic executor: more than " + std::to_string(kMaxTasks) +
                                " tasks");
  }
  if (info.divider == 0 || info.phase >= info.divider || fn.fn == nullptr) {
    throw std::invalid_argument(std::string("cyclic executor: task '") + info.name +
                                "': divider must be >= 1, phase in [0, divider), function set");
  }
  tasks_[count_].info = info;
  tasks_[count_].fn = fn;
  return count_++;
}

void CyclicExecutor::on_cycle(const CycleInfo& info) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    Slot& s = tasks_[i];
    if (info.period_index % s.info.divider != s.info.phase) continue;
    const int64_t start = clock_.now_ns();
    s.fn(info);
    const int64_t end = clock_.now_ns();
    TaskStats& st = s.stats;
    st.exec_time.record(end - start);
    ++st.runs;
    // The task's own deadline is its next release.
    if (end > info.deadline_ns + static_cast<int64_t>(s.info.divider) * base_period_ns_)
      ++st.overruns;
    if (st.last_start_ns >= 0) {
      const int64_t period = start - st.last_start_ns;
      st.period_min_ns = st.runs == 2 ? period : std::min(st.period_min_ns, period);
      st.period_max_ns = std::max(st.period_max_ns, period);
    }
    st.last_start_ns = start;
  }
}

}  // namespace hil::rt
