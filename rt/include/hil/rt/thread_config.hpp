#pragma once
// What a real-time thread asks for, and what it was actually granted. The rig prints both at
// start-up so nobody mistakes a run without SCHED_FIFO or without locked memory for a real-time
// one.
#include <string>
#include <vector>

namespace hil::rt {

enum class SchedPolicy { kOther, kFifo, kRr, kDeadline };

struct ThreadConfig {
  SchedPolicy policy = SchedPolicy::kFifo;
  int priority = 80;        // 1..99 for FIFO/RR, ignored for OTHER
  int cpu = -1;             // pin to this CPU; -1 = no affinity change
  bool lock_memory = true;  // mlockall(MCL_CURRENT | MCL_FUTURE) + malloc tuning
  std::size_t prefault_stack_bytes =
      256 * 1024;  // touched once so the loop never page-faults on it
  // SCHED_DEADLINE parameters (runtime <= deadline <= period), used when policy == kDeadline.
  int64_t dl_runtime_ns = 50'000, dl_deadline_ns = 100'000, dl_period_ns = 100'000;
};

// Holds /dev/cpu_dma_latency at a target (0 = keep CPUs out of deep idle states) while alive.
class CpuDmaLatencyHold {
 public:
  CpuDmaLatencyHold() = default;
  ~CpuDmaLatencyHold();
  CpuDmaLatencyHold(const CpuDmaLatencyHold&) = delete;
  CpuDmaLatencyHold& operator=(const CpuDmaLatencyHold&) = delete;
  // Returns a line for the start-up report ("asked ..., got/NOT granted ...").
  std::string hold(int32_t latency_us);
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

struct RtGrant {
  bool policy_granted = false;
  bool affinity_granted = false;
  bool memory_locked = false;
  std::vector<std::string> notes;  // one line per item: "asked X, got Y (reason)"
  long thread_id = 0;              // the loop thread's kernel TID (for chrt, taskset, ps, strace)
  bool fully_granted() const { return policy_granted && affinity_granted && memory_locked; }
};

// Process-wide: mlockall and malloc tuning (no trimming, no mmap'd chunks) so memory allocated at
// start-up stays resident. Call once, before the loop thread starts.
void lock_process_memory(RtGrant& grant);

// Applies policy, priority and affinity to the calling thread and prefaults its stack.
void apply_to_current_thread(const ThreadConfig& config, RtGrant& grant);

const char* to_string(SchedPolicy policy);

}  // namespace hil::rt
