#include "hil/rt/thread_config.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace hil::rt {
namespace {

int native_policy(SchedPolicy p) {
  switch (p) {
    case SchedPolicy::kFifo:
      return SCHED_FIFO;
    case SchedPolicy::kRr:
      return SCHED_RR;
    case SchedPolicy::kOther:
      break;
  }
  return SCHED_OTHER;
}

// Touch a stack region of the given size so its pages are mapped (and locked) before the loop.
[[gnu::noinline]] void prefault_stack(std::size_t bytes) {
  constexpr std::size_t kChunk = 4096;
  unsigned char chunk[kChunk];
  std::memset(chunk, 0, kChunk);
  asm volatile("" : : "r"(chunk) : "memory");  // keep the writes: the point is touching the pages
  if (bytes > kChunk) prefault_stack(bytes - kChunk);
}

}  // namespace

const char* to_string(SchedPolicy policy) {
  switch (policy) {
    case SchedPolicy::kFifo:
      return "SCHED_FIFO";
    case SchedPolicy::kRr:
      return "SCHED_RR";
    case SchedPolicy::kOther:
      break;
  }
  return "SCHED_OTHER";
}

void lock_process_memory(RtGrant& grant) {
  // Keep freed memory in the process and never serve allocations from fresh mmaps: after start-up
  // no allocation (on any thread) can make the kernel fault in new pages behind the loop's back.
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_MMAP_MAX, 0);
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    grant.memory_locked = true;
    grant.notes.emplace_back("memory: asked mlockall, got it");
  } else {
    grant.notes.emplace_back(std::string("memory: asked mlockall, NOT granted (") +
                             std::strerror(errno) + "; page faults may add latency)");
  }
}

void apply_to_current_thread(const ThreadConfig& config, RtGrant& grant) {
  const int policy = native_policy(config.policy);
  sched_param param{};
  param.sched_priority = config.policy == SchedPolicy::kOther ? 0 : config.priority;
  const int rc = pthread_setschedparam(pthread_self(), policy, &param);
  if (rc == 0) {
    grant.policy_granted = true;
    grant.notes.push_back(std::string("scheduling: asked ") + to_string(config.policy) +
                          " priority " + std::to_string(param.sched_priority) + ", got it");
  } else {
    grant.notes.push_back(std::string("scheduling: asked ") + to_string(config.policy) +
                          " priority " + std::to_string(param.sched_priority) +
                          ", NOT granted (" + std::strerror(rc) + "), running SCHED_OTHER");
  }
  if (config.cpu < 0) {
    grant.affinity_granted = true;
    grant.notes.emplace_back("affinity: none asked");
  } else {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(config.cpu), &set);
    const int arc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    grant.affinity_granted = arc == 0;
    grant.notes.push_back("affinity: asked CPU " + std::to_string(config.cpu) +
                          (arc == 0 ? ", got it" : std::string(", NOT granted (") +
                                                       std::strerror(arc) + ")"));
  }
  if (config.prefault_stack_bytes > 0) prefault_stack(config.prefault_stack_bytes);
}

}  // namespace hil::rt
