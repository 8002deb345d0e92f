#pragma once
// The DUT as a child process (the reference firmware, or any command that speaks the protocol).
// "{tty}" in the command is replaced by the serial path the rig hands over, "{preset}" by the
// rig's plant preset (so the firmware is configured from the same file).
#include <sys/types.h>

#include <string>

#include "hil/rt/child_process.hpp"

namespace hil::rig {

class DutProcess {
 public:
  DutProcess() = default;
  ~DutProcess();
  DutProcess(const DutProcess&) = delete;
  DutProcess& operator=(const DutProcess&) = delete;

  // Starts `/bin/sh -c command` with {tty} and {preset} substituted, in a process group of its own;
  // throws std::runtime_error on failure.
  void start(const std::string& command_template, const std::string& tty_path,
             const std::string& preset_path = "");
  // SIGTERM to the whole group, then SIGKILL after the grace period; returns the shell's exit
  // status text ("not started" when there is no DUT).
  std::string stop(int grace_ms = 1000);
  bool running() { return child_.running(); }
  pid_t pid() const { return child_.started() ? child_.pid() : -1; }
  const std::string& command() const { return command_; }

  static std::string substitute(const std::string& command_template, const std::string& tty_path,
                                const std::string& preset_path = "");

 private:
  hil::rt::ChildProcess child_;
  std::string command_;
};

}  // namespace hil::rig
