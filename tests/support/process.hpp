#pragma once
// Real child processes for end-to-end tests: start, wait with a timeout, kill.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace hil::test {

class Process {
 public:
  // argv[0] is the executable path. stdout/stderr go to `log_path` when given.
  explicit Process(std::vector<std::string> argv, const std::string& log_path = "");
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  // Waits for exit; returns the exit status (128 + signal when killed), or -1 on time-out.
  int wait(std::chrono::milliseconds timeout);
  void signal(int sig);
  bool running();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

std::string read_file(const std::string& path);
std::string make_temp_dir();

}  // namespace hil::test
