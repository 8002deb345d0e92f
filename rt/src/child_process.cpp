#include "hil/rt/child_process.hpp"

#include <fcntl.h>
#include <linux/capability.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>

#include "hil/rt/proc_stat.hpp"

extern char** environ;

namespace hil::rt {
namespace {

std::string command_text(const ChildSpec& spec) {
  if (spec.argv.size() == 3 && spec.argv[0] == "/bin/sh" && spec.argv[1] == "-c") {
    return spec.argv[2];
  }
  std::string out;
  for (const auto& a : spec.argv) out += (out.empty() ? "" : " ") + a;
  return out;
}

// Opened here rather than in the child so a bad path is reported as such, not as an exec error.
int open_output(const ChildSpec& spec, const std::string& command) {
  std::filesystem::path path(spec.output_path);
  if (path.is_relative() && !spec.working_dir.empty()) path = spec.working_dir / path;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::runtime_error("cannot start '" + command + "': cannot create its output file " +
                             path.string() + ": " + std::strerror(errno));
  }
  return fd;
}

// RAII for the posix_spawn attribute and file-action objects.
struct SpawnSetup {
  posix_spawnattr_t attr;
  posix_spawn_file_actions_t actions;
  SpawnSetup() {
    posix_spawnattr_init(&attr);
    posix_spawn_file_actions_init(&actions);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

void configure(SpawnSetup& s, int output_fd, const std::string& working_dir) {
  // Not the rig's SCHED_FIFO, blocked signals or ignored ones.
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&s.attr, &none);
  sigset_t all;
  sigfillset(&all);
  posix_spawnattr_setsigdefault(&s.attr, &all);
  sched_param sp{};
  posix_spawnattr_setschedpolicy(&s.attr, SCHED_OTHER);
  posix_spawnattr_setschedparam(&s.attr, &sp);
  // Its own process group (id = its pid), so the whole tree can be signalled at once.
  posix_spawnattr_setpgroup(&s.attr, 0);
  posix_spawnattr_setflags(&s.attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF |
                                        POSIX_SPAWN_SETSCHEDULER | POSIX_SPAWN_SETPGROUP);
  if (output_fd >= 0) {
    posix_spawn_file_actions_adddup2(&s.actions, output_fd, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&s.actions, output_fd, STDERR_FILENO);
  }
  // Whatever the parent forgot to mark FD_CLOEXEC (pty master, sockets, logs) stays behind.
  posix_spawn_file_actions_addclosefrom_np(&s.actions, STDERR_FILENO + 1);
  if (!working_dir.empty()) posix_spawn_file_actions_addchdir_np(&s.actions, working_dir.c_str());
}

// The environment minus what systemd tells only the service's main process: a child that saw
// NOTIFY_SOCKET could send READY or WATCHDOG for the service (NotifyAccess=all) or be confused
// by a WATCHDOG_PID that is not its own.
std::vector<char*> child_environment() {
  std::vector<char*> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string_view entry(*e);
    if (entry.starts_with("NOTIFY_SOCKET=") || entry.starts_with("WATCHDOG_PID=") ||
        entry.starts_with("WATCHDOG_USEC=")) {
      continue;
    }
    env.push_back(*e);
  }
  env.push_back(nullptr);
  return env;
}

bool has_ambient_capabilities() {
  for (int cap = 0; cap <= CAP_LAST_CAP; ++cap) {
    if (::prctl(PR_CAP_AMBIENT, PR_CAP_AMBIENT_IS_SET, cap, 0, 0) == 1) return true;
  }
  return false;
}

// Capabilities belong to a thread, and posix_spawn's child starts as a copy of the calling one.
// Clearing the ambient set of the caller would take it from every later child of that thread, so
// a child without them is spawned from a short-lived thread that clears its own set first.
int spawn_without_ambient_capabilities(const std::function<int()>& spawn) {
  int rc = 0;
  std::thread spawner([&] {
    rc = ::prctl(PR_CAP_AMBIENT, PR_CAP_AMBIENT_CLEAR_ALL, 0, 0, 0) == 0 ? spawn() : errno;
  });
  spawner.join();
  return rc;
}

// Whether a process other than a zombie is in group `pgid`. Orphans that died stay zombies until
// init reaps them, which in a container may be never; they must not hold stop() for its grace.
bool live_member_in_group(pid_t pgid) {
  for (const ProcStat& p : list_processes()) {
    if (p.pgrp == pgid && !p.gone()) return true;
  }
  return false;
}

}  // namespace

ChildSpec ChildSpec::shell(const std::string& command) {
  ChildSpec spec;
  spec.argv = {"/bin/sh", "-c", command};
  return spec;
}

int exit_code(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return -1;
}

std::string describe_wait_status(int wait_status, const std::string& command) {
  if (WIFEXITED(wait_status)) {
    const int code = WEXITSTATUS(wait_status);
    std::string text = "exited with status " + std::to_string(code);
    if (code == 127) text += " (command not found or not executable: '" + command + "')";
    return text;
  }
  if (WIFSIGNALED(wait_status)) {
    return std::string("killed by signal ") + strsignal(WTERMSIG(wait_status));
  }
  return "ended";
}

ChildProcess::ChildProcess(const ChildSpec& spec) : command_(command_text(spec)) {
  if (spec.argv.empty()) throw std::invalid_argument("ChildProcess: empty argv");
  const int output_fd = spec.output_path.empty() ? -1 : open_output(spec, command_);
  std::vector<char*> args;
  for (const auto& a : spec.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<char*> env = child_environment();
  int rc = 0;
  {
    SpawnSetup setup;
    configure(setup, output_fd, spec.working_dir);
    // glibc reports a failed exec (or chdir) of the child as posix_spawn's result.
    const auto spawn = [&] {
      return spec.search_path ? posix_spawnp(&pid_, args[0], &setup.actions, &setup.attr,
                                             args.data(), env.data())
                              : posix_spawn(&pid_, args[0], &setup.actions, &setup.attr,
                                            args.data(), env.data());
    };
    rc = !spec.keep_ambient_capabilities && has_ambient_capabilities()
             ? spawn_without_ambient_capabilities(spawn)
             : spawn();
  }
  if (output_fd >= 0) ::close(output_fd);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start '" + command_ + "': " + std::strerror(rc));
  }
}

ChildProcess::~ChildProcess() {
  if (started()) stop(std::chrono::milliseconds(200));
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)),
      command_(std::move(other.command_)),
      status_(other.status_),
      exited_(other.exited_),
      group_gone_(other.group_gone_) {}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    if (started()) stop(std::chrono::milliseconds(200));
    pid_ = std::exchange(other.pid_, -1);
    command_ = std::move(other.command_);
    status_ = other.status_;
    exited_ = other.exited_;
    group_gone_ = other.group_gone_;
  }
  return *this;
}

bool ChildProcess::running() {
  if (pid_ <= 0 || exited_) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    status_ = status;
    exited_ = true;
    return false;
  }
  if (r < 0 && errno == ECHILD) {  // reaped elsewhere: nothing left to wait for
    exited_ = true;
    return false;
  }
  return true;
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  if (!started()) return std::nullopt;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
        std::chrono::milliseconds(5), deadline - now));
  }
  return exit_code(status_);
}

bool ChildProcess::group_alive() {
  if (group_gone_ || pid_ <= 0) return false;
  // A group id is not reused while any member lives (zombies included), so this reaches only
  // what the child started.
  if (::kill(-pid_, 0) != 0 && errno == ESRCH) group_gone_ = true;
  return !group_gone_ && live_member_in_group(pid_);
}

void ChildProcess::signal(int sig) {
  if (running()) ::kill(pid_, sig);
}

void ChildProcess::signal_group(int sig) {
  if (group_alive()) ::kill(-pid_, sig);
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  if (!started()) return -1;
  signal_group(SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (std::chrono::steady_clock::now() < deadline && (running() || group_alive())) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  signal_group(SIGKILL);
  if (running()) {
    int status = 0;
    if (::waitpid(pid_, &status, 0) == pid_) status_ = status;  // SIGKILLed: returns promptly
    exited_ = true;
  }
  return exit_code(status_);
}

std::string ChildProcess::status_text() const {
  if (!started()) return "not started";
  if (!exited_) return "running";
  return describe_wait_status(status_, command_);
}

}  // namespace hil::rt
