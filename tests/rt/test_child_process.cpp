// hil::rt::ChildProcess: group stop, time-outs, exec failures, status decoding, fd hygiene, what
// a child of a systemd service inherits (environment, ambient capabilities).
#include "hil/rt/child_process.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/capability.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "process.hpp"

namespace {

using hil::rt::ChildProcess;
using hil::rt::ChildSpec;
using namespace std::chrono_literals;

using hil::test::make_temp_dir;
using hil::test::process_alive;
using hil::test::read_file;
using hil::test::read_pid_file;

bool gone_within(pid_t pid, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (process_alive(pid)) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

TEST(ChildProcess, ExitCodeAndSignalAreDecoded) {
  ChildProcess exits(ChildSpec::shell("exit 3"));
  EXPECT_EQ(exits.wait(5s), 3);
  EXPECT_EQ(exits.status_text(), "exited with status 3");
  ChildProcess killed(ChildSpec::shell("kill -TERM $$; sleep 5"));
  EXPECT_EQ(killed.wait(5s), 128 + SIGTERM);
  EXPECT_EQ(killed.status_text(), std::string("killed by signal ") + strsignal(SIGTERM));
  EXPECT_EQ(ChildProcess().status_text(), "not started");
}

TEST(ChildProcess, RunsInItsOwnProcessGroup) {
  ChildProcess child(ChildSpec::shell("sleep 30"));
  EXPECT_EQ(getpgid(child.pid()), child.pid());
  EXPECT_NE(getpgid(child.pid()), getpgrp());
}

// The shell forks for a compound command: the sleep is a grandchild; stop() must end it.
TEST(ChildProcess, StopReachesAGrandchild) {
  const std::string dir = make_temp_dir();
  ChildProcess child(ChildSpec::shell("sleep 60 & echo $! > " + dir + "/pid; wait"));
  const pid_t grandchild = read_pid_file(dir + "/pid");
  ASSERT_GT(grandchild, 0);
  ASSERT_TRUE(process_alive(grandchild));
  EXPECT_EQ(child.stop(2s), 128 + SIGTERM);
  EXPECT_TRUE(gone_within(grandchild, 2s)) << "the grandchild survived stop()";
  EXPECT_FALSE(child.running());
}

// Even after the direct child exited, its orphans are still in the group and stop() ends them.
TEST(ChildProcess, StopReachesOrphansOfAnExitedChild) {
  const std::string dir = make_temp_dir();
  ChildProcess child(ChildSpec::shell("sleep 60 & echo $! > " + dir + "/pid"));
  const pid_t orphan = read_pid_file(dir + "/pid");
  ASSERT_GT(orphan, 0);
  EXPECT_EQ(child.wait(5s), 0);
  ASSERT_TRUE(process_alive(orphan));
  child.stop(2s);
  EXPECT_TRUE(gone_within(orphan, 2s));
}

// SIGTERM ignored: SIGKILL after the grace period, and stop() does not hang.
TEST(ChildProcess, StopKillsAfterTheGracePeriod) {
  const std::string dir = make_temp_dir();
  ChildProcess child(
      ChildSpec::shell("trap '' TERM; sleep 60 & echo $! > " + dir + "/pid; wait; wait"));
  const pid_t grandchild = read_pid_file(dir + "/pid");
  ASSERT_GT(grandchild, 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(child.stop(300ms), 128 + SIGKILL);
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_GE(took, 300ms);
  EXPECT_LT(took, 5s);
  EXPECT_TRUE(gone_within(grandchild, 2s));
}

TEST(ChildProcess, WaitTimesOutInsteadOfHanging) {
  ChildProcess child(ChildSpec::shell("sleep 30"));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(child.wait(100ms), std::nullopt);
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_GE(took, 100ms);
  EXPECT_LT(took, 3s);
  EXPECT_TRUE(child.running());
  EXPECT_EQ(child.status_text(), "running");
}

TEST(ChildProcess, ExecFailureNamesTheCommand) {
  ChildSpec missing;
  missing.argv = {"/nonexistent/hil-fw", "--link", "x"};
  try {
    ChildProcess child(missing);
    FAIL() << "started a missing executable";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/hil-fw --link x'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOENT)), std::string::npos) << e.what();
  }
  ChildSpec on_path;
  on_path.argv = {"hil-no-such-command-xyz"};
  on_path.search_path = true;
  EXPECT_THROW(ChildProcess{on_path}, std::runtime_error);
  // Through the shell the failure is its status 127; the text says what could not be run.
  ChildProcess shell(ChildSpec::shell("hil-no-such-command-xyz --flag"));
  EXPECT_EQ(shell.wait(5s), 127);
  EXPECT_NE(shell.status_text().find("'hil-no-such-command-xyz --flag'"), std::string::npos)
      << shell.status_text();
}

TEST(ChildProcess, OutputFileGetsStdoutAndStderr) {
  const std::string dir = make_temp_dir();
  ChildSpec spec = ChildSpec::shell("echo to-out; echo to-err >&2; pwd");
  spec.working_dir = dir;
  spec.output_path = "log.txt";  // relative to working_dir
  ChildProcess child(spec);
  ASSERT_EQ(child.wait(5s), 0);
  const std::string log = read_file(dir + "/log.txt");
  EXPECT_NE(log.find("to-out"), std::string::npos) << log;
  EXPECT_NE(log.find("to-err"), std::string::npos) << log;
  EXPECT_NE(log.find(std::filesystem::canonical(dir).string()), std::string::npos) << log;
  ChildSpec bad = ChildSpec::shell("true");
  bad.output_path = dir + "/no/such/dir/log.txt";
  try {
    ChildProcess c(bad);
    FAIL() << "started with an uncreatable output file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.output_path), std::string::npos) << e.what();
  }
}

// A descriptor the parent did not mark FD_CLOEXEC (like a pty master) is not inherited.
TEST(ChildProcess, InheritsOnlyStandardDescriptors) {
  const int fd = ::open("/dev/null", O_RDONLY);  // deliberately without O_CLOEXEC
  ASSERT_GT(fd, 2);
  ChildProcess child(
      ChildSpec::shell("[ -e /proc/self/fd/" + std::to_string(fd) + " ] && exit 9; exit 0"));
  EXPECT_EQ(child.wait(5s), 0) << "fd " << fd << " leaked into the child";
  ::close(fd);
}

// A parent that blocks SIGTERM (hil-soak does, to sigtimedwait for it) still gets a child that
// SIGTERM ends.
TEST(ChildProcess, ChildStartsWithAnEmptySignalMask) {
  sigset_t term, old;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &term, &old);
  ChildProcess child(ChildSpec::shell("exec sleep 30"));
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  std::this_thread::sleep_for(50ms);
  child.signal(SIGTERM);
  EXPECT_EQ(child.wait(5s), 128 + SIGTERM);
}

TEST(ChildProcess, MovedFromOwnsNothing) {
  ChildProcess a(ChildSpec::shell("sleep 30"));
  const pid_t pid = a.pid();
  ChildProcess b(std::move(a));
  EXPECT_FALSE(a.started());
  EXPECT_EQ(b.pid(), pid);
  EXPECT_TRUE(b.running());
  b = ChildProcess();  // stops the old child
  EXPECT_TRUE(gone_within(pid, 2s));
}

// systemd gives the service's main process NOTIFY_SOCKET and, with WatchdogSec=, WATCHDOG_PID and
// WATCHDOG_USEC. A DUT command that inherited them could ping the watchdog for the rig.
TEST(ChildProcess, ChildDoesNotGetTheServicesNotifyVariables) {
  const std::string dir = make_temp_dir();
  setenv("NOTIFY_SOCKET", "/run/systemd/notify", 1);
  setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
  setenv("WATCHDOG_USEC", "2000000", 1);
  setenv("HIL_TEST_KEPT", "yes", 1);
  ChildSpec spec = ChildSpec::shell("env");
  spec.output_path = dir + "/env.txt";
  ChildProcess child(spec);
  EXPECT_EQ(child.wait(5s), 0);
  for (const char* name : {"NOTIFY_SOCKET", "WATCHDOG_PID", "WATCHDOG_USEC", "HIL_TEST_KEPT"})
    unsetenv(name);
  const std::string env = read_file(dir + "/env.txt");
  EXPECT_EQ(env.find("NOTIFY_SOCKET="), std::string::npos) << env;
  EXPECT_EQ(env.find("WATCHDOG_PID="), std::string::npos) << env;
  EXPECT_EQ(env.find("WATCHDOG_USEC="), std::string::npos) << env;
  EXPECT_NE(env.find("HIL_TEST_KEPT=yes"), std::string::npos) << "the rest of the environment";
}

// The child's CapAmb line of /proc/self/status, as a number.
uint64_t child_ambient_capabilities(bool keep, const std::string& dir) {
  ChildSpec spec = ChildSpec::shell("sed -n 's/^CapAmb:\\t*//p' /proc/self/status");
  spec.output_path = dir + "/cap.txt";
  spec.keep_ambient_capabilities = keep;
  ChildProcess child(spec);
  EXPECT_EQ(child.wait(5s), 0);
  return std::stoull(read_file(dir + "/cap.txt"), nullptr, 16);
}

// hil-rig@.service's AmbientCapabilities= (CAP_SYS_NICE, for a --policy deadline drop-in) must
// not reach the DUT command. Raises CAP_SYS_NICE into this thread's ambient set, which needs it
// in the permitted set: run as root (CI and the development VM are).
TEST(ChildProcess, AmbientCapabilitiesAreDroppedUnlessKept) {
  ASSERT_EQ(geteuid(), 0u) << "this test raises an ambient capability and needs root";
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2]{};
  ASSERT_EQ(syscall(SYS_capget, &header, data), 0) << std::strerror(errno);
  data[CAP_SYS_NICE / 32].inheritable |= 1u << (CAP_SYS_NICE % 32);
  ASSERT_EQ(syscall(SYS_capset, &header, data), 0) << std::strerror(errno);
  ASSERT_EQ(prctl(PR_CAP_AMBIENT, PR_CAP_AMBIENT_RAISE, CAP_SYS_NICE, 0, 0), 0)
      << std::strerror(errno);
  const std::string dir = make_temp_dir();
  const uint64_t nice_bit = uint64_t{1} << CAP_SYS_NICE;
  EXPECT_EQ(child_ambient_capabilities(false, dir), 0u);
  EXPECT_EQ(child_ambient_capabilities(true, dir), nice_bit);
  // Dropping them for one child took nothing from the parent's thread.
  EXPECT_EQ(prctl(PR_CAP_AMBIENT, PR_CAP_AMBIENT_IS_SET, CAP_SYS_NICE, 0, 0), 1);
  EXPECT_EQ(child_ambient_capabilities(true, dir), nice_bit);
  prctl(PR_CAP_AMBIENT, PR_CAP_AMBIENT_CLEAR_ALL, 0, 0, 0);
}

}  // namespace
