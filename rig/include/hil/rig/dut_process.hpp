#pragma once
// The DUT as a child process (the reference firmware, or any command that speaks the protocol).
// "{tty}" in the command is replaced by the serial path the rig hands over.
#include <sys/types.h>

#include <string>

namespace hil::rig {

class DutProcess {
 public:
  DutProcess() = default;
  ~DutProcess();
  DutProcess(const DutProcess&) = delete;
  DutProcess& operator=(const DutProcess&) = delete;

  // Starts `/bin/sh -c command` with {tty} substituted, in a process group of its own; throws
  // std::runtime_error on failure.
  void start(const std::string& command_template, const std::string& tty_path);
  // SIGTERM to the whole group, then SIGKILL after the grace period; returns the shell's exit
  // status text.
  std::string stop(int grace_ms = 1000);
  bool running();
  pid_t pid() const { return pid_; }
  const std::string& command() const { return command_; }

  static std::string substitute(const std::string& command_template, const std::string& tty_path);

 private:
  pid_t pid_ = -1;
  std::string command_;
  int status_ = 0;
  bool exited_ = false;
};

}  // namespace hil::rig
