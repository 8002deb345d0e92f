// hil::rt::StopSignals with real signals. Every scenario that receives a signal runs in a forked
// child (a stop request unblocks the signals for good in the thread that took it), which reports
// by its exit status; the parent sends the signals with kill(2).
#include "hil/rt/stop_signals.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <thread>

#include "hil/rt/clock.hpp"

namespace hil::rt {
namespace {

constexpr int64_t kLongNs = 5'000'000'000;

struct Child {
  pid_t pid = -1;
  int from_child = -1;  // the child writes one byte per step it reaches
};

// Runs body(write_fd) in a child; its return value is the child's exit code.
Child start_child(const std::function<int(int)>& body) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    _exit(body(fds[1]));
  }
  close(fds[1]);
  return {pid, fds[0]};
}

void step(int fd) {
  const char c = 's';
  (void)!write(fd, &c, 1);
}

bool await_step(const Child& c) {
  char ch = 0;
  return read(c.from_child, &ch, 1) == 1;
}

int wait_status(const Child& c) {
  int status = 0;
  waitpid(c.pid, &status, 0);
  close(c.from_child);
  return status;
}

TEST(StopSignals, WaitTimesOutWithoutASignal) {
  StopSignals stop;
  const int64_t start = monotonic_ns();
  EXPECT_FALSE(stop.wait_ns(50'000'000));
  EXPECT_GE(monotonic_ns() - start, 50'000'000);
  EXPECT_FALSE(stop.requested());
  EXPECT_EQ(stop.signal_number(), 0);
}

TEST(StopSignals, ASignalFromOutsideIsAStopRequestNotADeath) {
  for (const int sig : {SIGINT, SIGTERM}) {
    const Child c = start_child([](int out) {
      StopSignals stop;
      step(out);
      const int64_t start = monotonic_ns();
      const bool got = stop.wait_ns(kLongNs);
      if (!got || monotonic_ns() - start >= kLongNs) return 1;
      return stop.requested() ? stop.signal_number() : 2;  // stays requested
    });
    ASSERT_GT(c.pid, 0);
    ASSERT_TRUE(await_step(c));
    kill(c.pid, sig);
    const int status = wait_status(c);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), sig);
  }
}

TEST(StopSignals, ThreadsStartedAfterwardsLeaveTheSignalToTheWaiter) {
  const Child c = start_child([](int out) {
    StopSignals stop;
    std::atomic<bool> done{false};
    std::thread busy([&] {
      while (!done.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    step(out);
    const bool got = stop.wait_ns(kLongNs);
    done.store(true);
    busy.join();
    return got ? 0 : 1;
  });
  ASSERT_TRUE(await_step(c));
  kill(c.pid, SIGTERM);
  const int status = wait_status(c);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(StopSignals, ASecondSignalKillsAtOnce) {
  const Child c = start_child([](int out) {
    StopSignals stop;
    step(out);
    if (!stop.wait_ns(kLongNs)) return 1;
    step(out);  // stopping... (a slow shutdown)
    sleep_until_ns(monotonic_ns() + kLongNs);
    return 0;
  });
  ASSERT_TRUE(await_step(c));
  kill(c.pid, SIGTERM);
  ASSERT_TRUE(await_step(c));
  const int64_t sent = monotonic_ns();
  kill(c.pid, SIGINT);
  const int status = wait_status(c);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exited " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_LT(monotonic_ns() - sent, 2'000'000'000);
}

// A process started with SIGINT ignored (nohup, a shell's background job) must still stop on it,
// and its second SIGINT must still kill (the first restores the default action).
TEST(StopSignals, AnInheritedIgnoredSignalStillStopsAndThenKills) {
  const Child c = start_child([](int out) {
    ::signal(SIGINT, SIG_IGN);
    StopSignals stop;
    step(out);
    if (!stop.wait_ns(kLongNs)) return 1;
    step(out);
    sleep_until_ns(monotonic_ns() + kLongNs);
    return 0;
  });
  ASSERT_TRUE(await_step(c));
  kill(c.pid, SIGINT);
  ASSERT_TRUE(await_step(c)) << "the first SIGINT was not a stop request";
  kill(c.pid, SIGINT);
  const int status = wait_status(c);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exited " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
}

}  // namespace
}  // namespace hil::rt
