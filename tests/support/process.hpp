#pragma once
// Real child processes for end-to-end tests: start, wait with a timeout, kill
// (hil::rt::ChildProcess underneath: own process group, only stdin/stdout/stderr inherited).
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "hil/rt/child_process.hpp"

namespace hil::test {

class Process {
 public:
  // argv[0] is the executable path. stdout/stderr go to `log_path` when given.
  explicit Process(std::vector<std::string> argv, const std::string& log_path = "");
  ~Process() = default;  // SIGTERM, then SIGKILL, to the whole group if still running
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  // Waits for exit; returns the exit status (128 + signal when killed), or -1 on time-out.
  int wait(std::chrono::milliseconds timeout);
  void signal(int sig) { child_.signal(sig); }
  bool running() { return child_.running(); }
  pid_t pid() const { return child_.pid(); }

 private:
  hil::rt::ChildProcess child_;
};

std::string read_file(const std::string& path);
std::string make_temp_dir();
// The pid a test's child wrote to `path` (polled for up to 5 s while the child starts), or -1.
pid_t read_pid_file(const std::string& path);
// Whether `pid` runs: false when it is gone or a zombie (a reparented zombie waits for init, which
// in a container may never reap it).
bool process_alive(pid_t pid);

}  // namespace hil::test
