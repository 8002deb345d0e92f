// DutProcess stops everything the DUT command started, not only the shell.
#include "hil/rig/dut_process.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include "process.hpp"

namespace {

using namespace std::chrono_literals;

pid_t read_pid(const std::string& path) {
  for (int i = 0; i < 500; ++i) {
    std::ifstream in(path);
    pid_t pid = 0;
    if (in >> pid && pid > 0) return pid;
    std::this_thread::sleep_for(10ms);
  }
  return -1;
}

bool alive(pid_t pid) {
  // A reaped (or never started) process is gone; a zombie waiting for init counts as gone too.
  if (kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string pid_field, comm, state;
  stat >> pid_field >> comm >> state;
  return state != "Z";
}

TEST(DutProcess, SubstitutesEveryTtyPlaceholder) {
  EXPECT_EQ(hil::rig::DutProcess::substitute("fw --link {tty} --log {tty}.log", "/dev/pts/3"),
            "fw --link /dev/pts/3 --log /dev/pts/3.log");
}

// A compound command makes /bin/sh fork instead of exec: the firmware is a grandchild. Stopping
// must still end it (an orphaned firmware would reconnect to the next pty with the same number).
TEST(DutProcess, StopEndsChildrenTheShellForked) {
  const std::string dir = hil::test::make_temp_dir();
  hil::rig::DutProcess dut;
  dut.start("sleep 60 & echo $! > " + dir + "/child.pid; wait; echo shell-done", "/dev/null");
  const pid_t child = read_pid(dir + "/child.pid");
  ASSERT_GT(child, 0);
  ASSERT_TRUE(alive(child));
  const std::string status = dut.stop(2000);
  EXPECT_FALSE(status.empty());
  for (int i = 0; i < 200 && alive(child); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(alive(child)) << "the shell's child survived stop(): " << status;
}

// A child that ignores SIGTERM is killed after the grace period.
TEST(DutProcess, StopKillsAChildThatIgnoresSigterm) {
  const std::string dir = hil::test::make_temp_dir();
  hil::rig::DutProcess dut;
  dut.start("trap '' TERM; sleep 60 & echo $! > " + dir + "/child.pid; wait", "/dev/null");
  const pid_t child = read_pid(dir + "/child.pid");
  ASSERT_GT(child, 0);
  const auto start = std::chrono::steady_clock::now();
  dut.stop(300);
  for (int i = 0; i < 200 && alive(child); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(alive(child));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 10s);
}

}  // namespace
