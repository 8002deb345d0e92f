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

using hil::test::process_alive;
using hil::test::read_pid_file;

TEST(DutProcess, SubstitutesEveryTtyPlaceholder) {
  EXPECT_EQ(hil::rig::DutProcess::substitute("fw --link {tty} --log {tty}.log", "/dev/pts/3"),
            "fw --link /dev/pts/3 --log /dev/pts/3.log");
  EXPECT_EQ(hil::rig::DutProcess::substitute("fw --plant-config {preset} --device {tty}",
                                             "/dev/pts/3", "/etc/hil/cart.toml"),
            "fw --plant-config /etc/hil/cart.toml --device /dev/pts/3");
}

// A compound command makes /bin/sh fork instead of exec: the firmware is a grandchild. Stopping
// must still end it (an orphaned firmware would reconnect to the next pty with the same number).
TEST(DutProcess, StopEndsChildrenTheShellForked) {
  const std::string dir = hil::test::make_temp_dir();
  hil::rig::DutProcess dut;
  dut.start("sleep 60 & echo $! > " + dir + "/child.pid; wait; echo shell-done", "/dev/null");
  const pid_t child = read_pid_file(dir + "/child.pid");
  ASSERT_GT(child, 0);
  ASSERT_TRUE(process_alive(child));
  const std::string status = dut.stop(2000);
  EXPECT_FALSE(status.empty());
  for (int i = 0; i < 200 && process_alive(child); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(process_alive(child)) << "the shell's child survived stop(): " << status;
}

// A child that ignores SIGTERM is killed after the grace period.
TEST(DutProcess, StopKillsAChildThatIgnoresSigterm) {
  const std::string dir = hil::test::make_temp_dir();
  hil::rig::DutProcess dut;
  dut.start("trap '' TERM; sleep 60 & echo $! > " + dir + "/child.pid; wait", "/dev/null");
  const pid_t child = read_pid_file(dir + "/child.pid");
  ASSERT_GT(child, 0);
  const auto start = std::chrono::steady_clock::now();
  dut.stop(300);
  for (int i = 0; i < 200 && process_alive(child); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(process_alive(child));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 10s);
}

}  // namespace
