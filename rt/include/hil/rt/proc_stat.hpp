#pragma once
// /proc/<pid>/stat, read in one place: the process spawner's group check, the soak's search for
// the firmware below the rig, and the tests' "is it gone" all need pid, name, state and parents.
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace hil::rt {

struct ProcStat {
  pid_t pid = 0;
  std::string comm;  // the name between the parentheses (may hold spaces and parentheses)
  char state = 0;    // R, S, D, Z (zombie), X (dead), T (stopped), ...
  pid_t ppid = 0;
  pid_t pgrp = 0;
  bool gone() const { return state == 'Z' || state == 'X'; }
};

// The process `pid`, or nothing when there is none (or it vanished while being read).
std::optional<ProcStat> read_proc_stat(pid_t pid);
// Every process visible in /proc.
std::vector<ProcStat> list_processes();

}  // namespace hil::rt
