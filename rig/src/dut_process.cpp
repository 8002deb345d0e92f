#include "hil/rig/dut_process.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace hil::rig {

DutProcess::~DutProcess() {
  stop(200);
}

std::string DutProcess::substitute(const std::string& command_template,
                                   const std::string& tty_path) {
  std::string out = command_template;
  const std::string key = "{tty}";
  for (std::size_t pos = out.find(key); pos != std::string::npos; pos = out.find(key, pos)) {
    out.replace(pos, key.size(), tty_path);
    pos += tty_path.size();
  }
  return out;
}

void DutProcess::start(const std::string& command_template, const std::string& tty_path) {
  command_ = substitute(command_template, tty_path);
  const char* argv[] = {"/bin/sh", "-c", command_.c_str(), nullptr};
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // The child must not inherit the rig's SCHED_FIFO or signal mask.
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  // Its own process group, so stop() reaches the firmware even when the shell does not exec it
  // (dash forks for compound commands): an orphaned firmware on a pty path keeps reopening
  // /dev/pts/N, and the next rig that gets that number would be driven by it.
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(
      &attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSCHEDULER | POSIX_SPAWN_SETPGROUP);
  sched_param sp{};
  posix_spawnattr_setschedpolicy(&attr, SCHED_OTHER);
  posix_spawnattr_setschedparam(&attr, &sp);
  const int rc =
      posix_spawn(&pid_, "/bin/sh", nullptr, &attr, const_cast<char* const*>(argv), environ);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start DUT command '" + command_ + "': " + std::strerror(rc));
  }
  exited_ = false;
}

bool DutProcess::running() {
  if (pid_ <= 0 || exited_) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) {
    exited_ = true;
    status_ = status;
    return false;
  }
  return true;
}

std::string DutProcess::stop(int grace_ms) {
  if (pid_ <= 0) return "not started";
  // The whole group: the shell and whatever it started. A group id is not reused while any
  // member lives, so signalling it after the shell was reaped still reaches only our children.
  const pid_t group = pid_;
  kill(-group, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
  while (std::chrono::steady_clock::now() < deadline && (running() || kill(-group, 0) == 0)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(-group, SIGKILL);  // ESRCH when every member already exited
  if (running()) {
    waitpid(pid_, &status_, 0);
    exited_ = true;
  }
  pid_ = -1;
  if (WIFEXITED(status_)) return "exited with status " + std::to_string(WEXITSTATUS(status_));
  if (WIFSIGNALED(status_)) return std::string("killed by signal ") + strsignal(WTERMSIG(status_));
  return "ended";
}

}  // namespace hil::rig
