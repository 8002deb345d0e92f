// hil-rig's sd_notify protocol against a test NOTIFY_SOCKET (an AF_UNIX datagram socket this test
// binds): READY=1 once the loop cycles, WATCHDOG=1 every tenth of WATCHDOG_USEC while it cycles,
// no pings while the loop is stalled on purpose (--debug-stall-after), a stall shorter than
// the timeout survived, an exit instead of READY when the loop never cycles, STOPPING=1 on SIGTERM.
// Also: the rig configuration file (--config) and its errors.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process.hpp"
#include "rig_verdict.hpp"

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

struct Message {
  Clock::time_point at;
  std::string text;
};

class NotifySocket {
 public:
  explicit NotifySocket(const std::string& path) : path_(path) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    path.copy(addr.sun_path, sizeof(addr.sun_path) - 1);
    unlink(path.c_str());
    ok_ = fd_ >= 0 && bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~NotifySocket() {
    if (fd_ >= 0) close(fd_);
    unlink(path_.c_str());
  }
  bool ok() const { return ok_; }

  // Collects messages until `stop` returns true for one of them or the timeout passes.
  template <class Stop>
  bool receive_until(std::vector<Message>& out, std::chrono::milliseconds timeout, Stop stop) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
      if (poll(&p, 1, static_cast<int>(std::max<int64_t>(1, left.count()))) <= 0) continue;
      char buf[4096];
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) continue;
      out.push_back({Clock::now(), std::string(buf, static_cast<size_t>(n))});
      if (stop(out.back())) return true;
    }
    return false;
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool ok_ = false;
};

bool has(const Message& m, const std::string& what) {
  return m.text.find(what) != std::string::npos;
}

nlohmann::json load_report(const std::string& path) {
  const std::string text = hil::test::read_file(path);
  return text.empty() ? nlohmann::json::object() : nlohmann::json::parse(text);
}

std::vector<std::string> rig_argv(const std::string& dir, std::vector<std::string> extra) {
  std::vector<std::string> a{HIL_RIG,   "--no-telemetry", "--link",
                             "pty",     "--dut-cmd",      std::string(HIL_FW) + " --link {tty}",
                             "--quiet", "--report-json",  dir + "/rig.json"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// hil-rig as systemd starts a Type=notify service: NOTIFY_SOCKET (this test's socket) and, when
// watchdog_usec is not empty, WATCHDOG_USEC. Through env(1): the test's own children never
// inherit these variables (hil::rt::ChildProcess drops them, as a service's DUT must not see them).
std::vector<std::string> service_argv(const std::string& dir, const std::string& watchdog_usec,
                                      std::vector<std::string> extra) {
  std::vector<std::string> a{"/usr/bin/env", "NOTIFY_SOCKET=" + dir + "/notify.sock"};
  if (!watchdog_usec.empty()) a.push_back("WATCHDOG_USEC=" + watchdog_usec);
  for (auto& arg : rig_argv(dir, std::move(extra))) a.push_back(std::move(arg));
  return a;
}

}  // namespace

TEST(SystemdNotify, ReadyWatchdogStallAndStopping) {
  const std::string dir = hil::test::make_temp_dir();
  NotifySocket sock(dir + "/notify.sock");
  ASSERT_TRUE(sock.ok());
  // Check and ping period = WATCHDOG_USEC / 10 = 100 ms; a stall is reported after a quarter of
  // WATCHDOG_USEC (250 ms), longer than the ~100 ms hiccups a loaded VM can impose on the loop
  // thread. The loop stalls 4 s after its first cycle.
  hil::test::Process rig(
      service_argv(dir, "1000000", {"--duration", "0", "--debug-stall-after", "4"}),
      dir + "/rig.log");

  std::vector<Message> msgs;
  ASSERT_TRUE(sock.receive_until(msgs, 15s, [](const Message& m) { return has(m, "READY=1"); }))
      << hil::test::read_file(dir + "/rig.log");
  const auto ready_at = msgs.back().at;
  EXPECT_NE(msgs.back().text.find("STATUS="), std::string::npos);

  // Pings while the loop cycles, until it reports the deliberate stall. On a loaded VM the loop
  // can still be held for a whole ping period once in a while: a stall reported well before the
  // hook's 4 s is such a hiccup, and pings resume after it.
  ASSERT_TRUE(sock.receive_until(msgs, 20s, [&](const Message& m) {
    return has(m, "loop stalled") && m.at - ready_at > 3500ms;
  })) << hil::test::read_file(dir + "/rig.log");
  const auto stalled_at = msgs.back().at;
  std::vector<Clock::time_point> pings;
  for (const auto& m : msgs) {
    if (has(m, "WATCHDOG=1")) pings.push_back(m.at);
  }
  ASSERT_GE(pings.size(), 4u) << "no regular watchdog pings before the stall";
  // At the configured interval: the median gap between pings is the 100 ms period (generous
  // bounds: the process-level schedule on a shared VM, not a precision measurement).
  std::vector<double> gaps_ms;
  for (size_t i = 1; i < pings.size(); ++i) {
    gaps_ms.push_back(std::chrono::duration<double, std::milli>(pings[i] - pings[i - 1]).count());
  }
  std::sort(gaps_ms.begin(), gaps_ms.end());
  const double median_ms = gaps_ms[gaps_ms.size() / 2];
  EXPECT_GT(median_ms, 70.0);
  EXPECT_LT(median_ms, 300.0);
  // Pings over the cycling time: about one per 100 ms (the stall begins ~4 s after READY).
  const double cycling_s = std::chrono::duration<double>(stalled_at - ready_at).count();
  EXPECT_GE(static_cast<double>(pings.size()), 0.5 * cycling_s / 0.1);

  // While stalled: no ping for 2.5 s (25 check periods).
  std::vector<Message> during;
  sock.receive_until(during, 2500ms, [](const Message&) { return false; });
  for (const auto& m : during)
    EXPECT_FALSE(has(m, "WATCHDOG=1")) << "ping while the loop is stalled";

  // SIGTERM: STOPPING=1, then a clean exit with a report.
  rig.signal(SIGTERM);
  std::vector<Message> stop;
  EXPECT_TRUE(sock.receive_until(stop, 10s, [](const Message& m) { return has(m, "STOPPING=1"); }));
  EXPECT_EQ(rig.wait(20s), 0) << hil::test::read_file(dir + "/rig.log");
  EXPECT_NE(hil::test::read_file(dir + "/rig.json").find("\"interrupted\": true"),
            std::string::npos);
}

// The margin: systemd restarts the service when no ping came for WATCHDOG_USEC. A 1.5 s stall of
// the loop against the units' 2 s must not lose a ping interval that makes a 2 s gap. With the
// check at half of WATCHDOG_USEC (1 s) the gap was at least 2 s and the rig was killed; with a
// tenth it is the stall plus at most 0.2 s.
TEST(SystemdNotify, StallShorterThanTheWatchdogTimeoutKeepsThePingGapBelowIt) {
  const std::string dir = hil::test::make_temp_dir();
  NotifySocket sock(dir + "/notify.sock");
  ASSERT_TRUE(sock.ok());
  hil::test::Process rig(
      service_argv(dir, "2000000",
                   {"--duration", "0", "--debug-stall-after", "2", "--debug-stall-for", "1.5"}),
      dir + "/rig.log");

  std::vector<Message> msgs;
  ASSERT_TRUE(sock.receive_until(msgs, 15s, [](const Message& m) { return has(m, "READY=1"); }))
      << hil::test::read_file(dir + "/rig.log");
  ASSERT_TRUE(sock.receive_until(msgs, 20s,
                                 [](const Message& m) { return has(m, "cycling again after a"); }))
      << "the stall was not reported over, or the loop never resumed\n"
      << hil::test::read_file(dir + "/rig.log");
  sock.receive_until(msgs, 1s, [](const Message&) { return false; });
  rig.signal(SIGTERM);
  EXPECT_EQ(rig.wait(20s), 0) << hil::test::read_file(dir + "/rig.log");

  std::vector<Clock::time_point> pings;
  bool stall_reported = false;
  for (const auto& m : msgs) {
    if (has(m, "WATCHDOG=1")) pings.push_back(m.at);
    stall_reported = stall_reported || has(m, "loop stalled");
  }
  EXPECT_TRUE(stall_reported) << "a 1.5 s stall is reported in STATUS=";
  ASSERT_GE(pings.size(), 3u);
  double max_gap_ms = 0;
  for (size_t i = 1; i < pings.size(); ++i) {
    max_gap_ms = std::max(
        max_gap_ms, std::chrono::duration<double, std::milli>(pings[i] - pings[i - 1]).count());
  }
  std::printf("longest gap between watchdog pings: %.0f ms (1.5 s stall, 2 s timeout)\n",
              max_gap_ms);
  // The stall itself is a lower bound: the loop did stop.
  EXPECT_GT(max_gap_ms, 1400.0);
  EXPECT_LT(max_gap_ms, 2000.0) << "systemd would have killed the rig (gap >= WATCHDOG_USEC)";
  const std::string log = hil::test::read_file(dir + "/rig.log");
  EXPECT_NE(log.find("cycling again after a stall of about"), std::string::npos) << log;
}

// A loop that never completes a cycle must not leave the unit in "activating" for its whole
// TimeoutStartSec=: no READY=1, and hil-rig exits with the runtime-error code (6).
TEST(SystemdNotify, LoopThatNeverCyclesExitsWithoutReady) {
  const std::string dir = hil::test::make_temp_dir();
  NotifySocket sock(dir + "/notify.sock");
  ASSERT_TRUE(sock.ok());
  hil::test::Process rig(
      service_argv(dir, "2000000", {"--duration", "0", "--debug-stall-after", "0"}),
      dir + "/rig.log");
  EXPECT_EQ(rig.wait(30s), 6) << hil::test::read_file(dir + "/rig.log");
  std::vector<Message> msgs;
  sock.receive_until(msgs, 100ms, [](const Message&) { return false; });
  for (const auto& m : msgs) EXPECT_FALSE(has(m, "READY=1")) << m.text;
  EXPECT_NE(hil::test::read_file(dir + "/rig.log").find("did not cycle within 5 s"),
            std::string::npos);
}

TEST(SystemdNotify, NoWatchdogWithoutWatchdogUsec) {
  const std::string dir = hil::test::make_temp_dir();
  NotifySocket sock(dir + "/notify.sock");
  ASSERT_TRUE(sock.ok());
  hil::test::Process rig(service_argv(dir, "", {"--duration", "2"}), dir + "/rig.log");
  std::vector<Message> msgs;
  EXPECT_TRUE(sock.receive_until(msgs, 15s, [](const Message& m) { return has(m, "STOPPING=1"); }));
  const int rc = rig.wait(20s);
  EXPECT_TRUE(hil::test::verdict_not_about_the_plant(rc, load_report(dir + "/rig.json")))
      << hil::test::read_file(dir + "/rig.log");
  bool ready = false;
  for (const auto& m : msgs) {
    ready = ready || has(m, "READY=1");
    EXPECT_FALSE(has(m, "WATCHDOG=1"));
  }
  EXPECT_TRUE(ready);
}

TEST(RigConfigFile, OptionsComeFromTheFile) {
  const std::string dir = hil::test::make_temp_dir();
  std::ofstream(dir + "/rig.toml") << "plant = \"rwp\"\nlink = \"pty\"\ndut-cmd = \"" << HIL_FW
                                   << " --link {tty}\"\nduration = 1.5\nno-telemetry = true\n"
                                   << "report-json = \"" << dir << "/from-config.json\"\n";
  hil::test::Process rig({HIL_RIG, "--config", dir + "/rig.toml", "--quiet"}, dir + "/rig.log");
  const int rc = rig.wait(30s);
  ASSERT_TRUE(hil::test::verdict_not_about_the_plant(rc, load_report(dir + "/from-config.json")))
      << hil::test::read_file(dir + "/rig.log");
  const std::string report = hil::test::read_file(dir + "/from-config.json");
  EXPECT_NE(report.find("\"duration_s\": 1.5"), std::string::npos) << report;
}

TEST(RigConfigFile, UnknownKeyNamesTheFileAndTheKey) {
  const std::string dir = hil::test::make_temp_dir();
  std::ofstream(dir + "/bad.toml") << "plant = \"rwp\"\ndurration = 3\n";
  hil::test::Process rig({HIL_RIG, "--config", dir + "/bad.toml"}, dir + "/rig.log");
  EXPECT_NE(rig.wait(10s), 0);
  const std::string log = hil::test::read_file(dir + "/rig.log");
  EXPECT_NE(log.find(dir + "/bad.toml"), std::string::npos) << log;
  EXPECT_NE(log.find("durration"), std::string::npos) << log;
}

TEST(RigConfigFile, OutOfRangeValueNamesTheKeyAndTheRange) {
  const std::string dir = hil::test::make_temp_dir();
  std::ofstream(dir + "/bad.toml") << "priority = 120\n";
  hil::test::Process rig({HIL_RIG, "--config", dir + "/bad.toml"}, dir + "/rig.log");
  EXPECT_NE(rig.wait(10s), 0);
  const std::string log = hil::test::read_file(dir + "/rig.log");
  EXPECT_NE(log.find(dir + "/bad.toml"), std::string::npos) << log;
  EXPECT_NE(log.find("priority"), std::string::npos) << log;
  EXPECT_NE(log.find("99"), std::string::npos) << log;
}
