#include "hil/rt/thread_config.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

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
    case SchedPolicy::kDeadline:
    case SchedPolicy::kOther:
      break;
  }
  return SCHED_OTHER;
}

// glibc 2.36 has no wrapper for sched_setattr; the kernel ABI is stable.
struct SchedAttr {
  uint32_t size;
  uint32_t sched_policy;
  uint64_t sched_flags;
  int32_t sched_nice;
  uint32_t sched_priority;
  uint64_t sched_runtime;
  uint64_t sched_deadline;
  uint64_t sched_period;
};
constexpr uint32_t kSchedDeadline = 6;

int set_deadline(const ThreadConfig& c) {
  SchedAttr attr{};
  attr.size = sizeof(attr);
  attr.sched_policy = kSchedDeadline;
  attr.sched_runtime = static_cast<uint64_t>(c.dl_runtime_ns);
  attr.sched_deadline = static_cast<uint64_t>(c.dl_deadline_ns);
  attr.sched_period = static_cast<uint64_t>(c.dl_period_ns);
  return syscall(SYS_sched_setattr, 0, &attr, 0) == 0 ? 0 : errno;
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
    case SchedPolicy::kDeadline:
      return "SCHED_DEADLINE";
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
  param.sched_priority =
      config.policy == SchedPolicy::kOther || config.policy == SchedPolicy::kDeadline
          ? 0
          : config.priority;
  const int rc = config.policy == SchedPolicy::kDeadline
                     ? set_deadline(config)
                     : pthread_setschedparam(pthread_self(), policy, &param);
  if (config.policy == SchedPolicy::kDeadline) {
    grant.policy_granted = rc == 0;
    grant.notes.push_back(
        "scheduling: asked SCHED_DEADLINE runtime/deadline/period " +
        std::to_string(config.dl_runtime_ns / 1000) + "/" +
        std::to_string(config.dl_deadline_ns / 1000) + "/" +
        std::to_string(config.dl_period_ns / 1000) + " us, " +
        (rc == 0 ? std::string("got it") : std::string("NOT granted (") + std::strerror(rc) + ")"));
  } else if (rc == 0) {
    grant.policy_granted = true;
    grant.notes.push_back(std::string("scheduling: asked ") + to_string(config.policy) +
                          " priority " + std::to_string(param.sched_priority) + ", got it");
  } else {
    grant.notes.push_back(std::string("scheduling: asked ") + to_string(config.policy) +
                          " priority " + std::to_string(param.sched_priority) + ", NOT granted (" +
                          std::strerror(rc) + "), running SCHED_OTHER");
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
    grant.notes.push_back(
        "affinity: asked CPU " + std::to_string(config.cpu) +
        (arc == 0 ? ", got it" : std::string(", NOT granted (") + std::strerror(arc) + ")"));
  }
  if (config.prefault_stack_bytes > 0) prefault_stack(config.prefault_stack_bytes);
}

CpuDmaLatencyHold::~CpuDmaLatencyHold() {
  if (fd_ >= 0) ::close(fd_);
}

std::string CpuDmaLatencyHold::hold(int32_t latency_us) {
  // The kernel keeps the request only while the file stays open.
  fd_ = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd_ >= 0 && ::write(fd_, &latency_us, sizeof(latency_us)) == sizeof(latency_us)) {
    return "cpu_dma_latency: asked " + std::to_string(latency_us) + " us, got it";
  }
  const std::string why = std::strerror(errno);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  return "cpu_dma_latency: asked " + std::to_string(latency_us) + " us, NOT granted (" + why + ")";
}

}  // namespace hil::rt
