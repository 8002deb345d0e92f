// hil-rig's sd_notify protocol against a test NOTIFY_SOCKET (an AF_UNIX datagram socket this test
// binds): READY=1 once the loop cycles, WATCHDOG=1 at half of WATCHDOG_USEC while it cycles, no
// pings while the loop is stalled on purpose (--debug-stall-after), STOPPING=1 on SIGTERM.
// Also: the rig configuration file (--config) and its errors.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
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

}  // namespace

TEST(SystemdNotify, ReadyWatchdogStallAndStopping) {
  const std::string dir = hil::test::make_temp_dir();
  NotifySocket sock(dir + "/notify.sock");
  ASSERT_TRUE(sock.ok());
  // Ping period = WATCHDOG_USEC / 2 = 500 ms: long against the ~100 ms hiccups a loaded VM can
  // impose on the loop thread. The loop stalls 4 s after its first cycle.
  setenv("NOTIFY_SOCKET", (dir + "/notify.sock").c_str(), 1);
  setenv("WATCHDOG_USEC", "1000000", 1);
  hil::test::Process rig(rig_argv(dir, {"--duration", "0", "--debug-stall-after", "4"}),
                         dir + "/rig.log");
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");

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
  // At the configured interval: the median gap between pings is the 500 ms period (generous
  // bounds: the process-level schedule on a shared VM, not a precision measurement).
  std::vector<double> gaps_ms;
  for (size_t i = 1; i < pings.size(); ++i) {
    gaps_ms.push_back(std::chrono::duration<double, std::milli>(pings[i] - pings[i - 1]).count());
  }
  std::sort(gaps_ms.begin(), gaps_ms.end());
  const double median_ms = gaps_ms[gaps_ms.size() / 2];
  EXPECT_GT(median_ms, 350.0);
  EXPECT_LT(median_ms, 1000.0);
  // Pings over the cycling time: about one per 500 ms (the stall begins ~4 s after READY).
  const double cycling_s = std::chrono::duration<double>(stalled_at - ready_at).count();
  EXPECT_GE(static_cast<double>(pings.size()), 0.5 * cycling_s / 0.5);

  // While stalled: no ping for 2.5 s (5 ping periods).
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

TEST(SystemdNotify, NoWatchdogWithoutWatchdogUsec) {
  const std::string dir = hil::test::make_temp_dir();
  NotifySocket sock(dir + "/notify.sock");
  ASSERT_TRUE(sock.ok());
  setenv("NOTIFY_SOCKET", (dir + "/notify.sock").c_str(), 1);
  hil::test::Process rig(rig_argv(dir, {"--duration", "2"}), dir + "/rig.log");
  unsetenv("NOTIFY_SOCKET");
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
