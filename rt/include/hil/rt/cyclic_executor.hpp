#pragma once
// Several tasks at their own rates on one periodic thread. Each task runs every `divider` base
// periods (at `phase` within them), so a 10 kHz loop runs a plant step every cycle and a sensor
// frame every 10th. A task overruns when it completes after its own next release; its execution
// time and start-to-start period are measured every run. No allocation after add().
#include <array>
#include <cstdint>

#include "hil/rt/clock.hpp"
#include "hil/rt/latency_histogram.hpp"
#include "hil/rt/periodic_loop.hpp"

namespace hil::rt {

// A task entry point without std::function (no allocation, no type erasure beyond a pointer).
struct TaskFn {
  void (*fn)(void* context, const CycleInfo& info) noexcept = nullptr;
  void* context = nullptr;
  void operator()(const CycleInfo& info) const noexcept { fn(context, info); }

  // TaskFn::bind<&Class::method>(object)
  template <auto Method, class T>
  static TaskFn bind(T* object) noexcept {
    return TaskFn{
        [](void* ctx, const CycleInfo& info) noexcept { (static_cast<T*>(ctx)->*Method)(info); },
        object};
  }
};

struct TaskStats {
  LatencyHistogram exec_time;
  uint64_t runs = 0;
  uint64_t overruns = 0;                         // completions after the task's next release
  int64_t period_min_ns = 0, period_max_ns = 0;  // start-to-start, over the run
  int64_t last_start_ns = -1;
};

struct TaskInfo {
  const char* name = "";
  uint32_t divider = 1;  // runs every `divider` base periods
  uint32_t phase = 0;    // ... in the periods where (period_index % divider) == phase
};

class CyclicExecutor : public CyclicTask {
 public:
  static constexpr std::size_t kMaxTasks = 8;

  // clock: what the per-task execution times and periods are taken from (a fake one in tests).
  explicit CyclicExecutor(int64_t base_period_ns, Clock clock = {})
      : base_period_ns_(base_period_ns), clock_(clock) {}

  // Setup time only; throws std::invalid_argument (too many tasks, divider 0, phase >= divider).
  std::size_t add(const TaskInfo& info, TaskFn fn);

  void on_cycle(const CycleInfo& info) noexcept override;

  std::size_t task_count() const noexcept { return count_; }
  const TaskInfo& task_info(std::size_t i) const noexcept { return tasks_[i].info; }
  const TaskStats& task_stats(std::size_t i) const noexcept { return tasks_[i].stats; }
  int64_t base_period_ns() const noexcept { return base_period_ns_; }

 private:
  struct Slot {
    TaskInfo info;
    TaskFn fn;
    TaskStats stats;
  };
  int64_t base_period_ns_;
  Clock clock_;
  std::array<Slot, kMaxTasks> tasks_{};
  std::size_t count_ = 0;
};

}  // namespace hil::rt
