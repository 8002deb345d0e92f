#pragma once
// The one way hil binaries and tests start a child process (DUT command, soak's rig and monitor,
// gnuplot, end-to-end test processes). Not for the loop thread: it allocates and sleeps.
//
// The child runs in a process group of its own, so stop() reaches whatever it forked (a shell
// that runs a compound command forks instead of exec'ing). It inherits only stdin/stdout/stderr
// (never the rig's pty master, sockets or log files), an empty signal mask, default signal
// dispositions and SCHED_OTHER. It does not inherit the service's conversation with systemd
// (NOTIFY_SOCKET, WATCHDOG_PID, WATCHDOG_USEC: they belong to the service's main process) nor,
// unless asked, its ambient capabilities (a DUT command or firmware needs none).
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace hil::rt {

struct ChildSpec {
  // argv[0] is the executable: a path, or a name looked up in PATH when search_path is set.
  std::vector<std::string> argv;
  bool search_path = false;
  // stdout and stderr both go to this file (created or truncated) when set.
  std::string output_path;
  // The child's working directory when set; a relative output_path is relative to it.
  std::string working_dir;
  // Keep the ambient capabilities across the exec (hil-soak's rig, which may need them for
  // SCHED_DEADLINE); by default the child starts with none.
  bool keep_ambient_capabilities = false;

  // `/bin/sh -c command`.
  static ChildSpec shell(const std::string& command);
};

// Exit status as one number: the exit code, or 128 + signal number (as the shell reports it).
int exit_code(int wait_status);
// "exited with status 0", "killed by signal Terminated"; status 127 (the shell's "command not
// found") adds which command could not be run.
std::string describe_wait_status(int wait_status, const std::string& command);

class ChildProcess {
 public:
  ChildProcess() = default;
  // Starts the child; throws std::runtime_error naming the command when it cannot be started
  // (the executable is missing or not executable, the output file cannot be created).
  explicit ChildProcess(const ChildSpec& spec);
  ~ChildProcess();  // stop(200 ms) if still running
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // False once the direct child has exited (it is then reaped) or before start.
  bool running();
  // Waits up to timeout for the direct child to exit; its exit_code(), or nullopt on time-out.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // SIGTERM to the whole group, SIGKILL to it after `grace` (or when the group is still there
  // once the child exited), then reaps the child. Returns its exit_code(); -1 if never started.
  int stop(std::chrono::milliseconds grace);
  // Sends sig to the child only (not its group), e.g. SIGTERM to let a rig write its report.
  void signal(int sig);
  // Sends sig to the whole group while any member may be alive.
  void signal_group(int sig);

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  const std::string& command() const { return command_; }
  // The raw wait status; valid once running() returned false after a start.
  int wait_status() const { return status_; }
  bool exited() const { return exited_; }
  // describe_wait_status() of the ended child, "running", or "not started".
  std::string status_text() const;

 private:
  bool group_alive();

  pid_t pid_ = -1;  // also the process group id
  std::string command_;
  int status_ = 0;
  bool exited_ = false;
  bool group_gone_ = false;
};

}  // namespace hil::rt
