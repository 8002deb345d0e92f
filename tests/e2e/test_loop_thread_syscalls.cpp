// The real hil-rig process, traced with strace: after start-up its loop thread makes only the
// bounded system calls of a cycle (sleep until the next release, non-blocking read and write on the
// link) and never a futex (no lock it could wait on, no condition variable). Also checks the
// cyclictest-format histogram the same run writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "hil/rt/cyclictest_format.hpp"
#include "process.hpp"

namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;
using hil::test::Process;

std::string find_strace() {
  for (const char* p : {"/usr/bin/strace", "/bin/strace"}) {
    if (access(p, X_OK) == 0) return p;
  }
  return "";
}

TEST(LoopThread, OnlyBoundedSyscallsAndNoFutexAfterStartUpWithEveryFeatureOn) {
  const std::string strace = find_strace();
  ASSERT_FALSE(strace.empty()) << "strace is missing: scripts/install-deps.sh installs it";
  const std::string dir = hil::test::make_temp_dir();
  const std::string rig_name = "e2e-strace-" + std::to_string(getpid());
  // Plant, pty link with the reference firmware, telemetry to DDS, RT log, stats: all on. Under
  // strace every syscall stops the thread, so the loop overruns; that exercises the overrun and
  // log paths too (no timing is asserted here).
  // LeakSanitizer cannot run under ptrace: off for the traced processes in ASan builds (harmless
  // otherwise); the untraced e2e tests keep it.
  Process rig({strace, "-E", "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1", "-f", "-qq", "-ff",
               "-o", dir + "/trace", HIL_RIG, "--rig-name", rig_name, "--link", "pty", "--dut-cmd",
               std::string(HIL_FW) + " --link {tty}", "--duration", "2", "--wait-for-dut", "10",
               "--dds-config", HIL_SOURCE_DIR "/config/dds-loopback.xml", "--report-json",
               dir + "/rig.json", "--histogram-file", dir + "/wakeup.hist",
               // Every fault kind of a scenario and a criterion of every kind, applied on the loop
               // thread (issue 14).
               "--scenario", HIL_SOURCE_DIR "/tests/e2e/data/every_fault_kind.toml"},
              dir + "/rig.log");
  // Under strace the loop overruns (exit 3, not judged) or the scenario's criteria fail (1):
  // the verdict is not what this test judges; anything else (a rig error, a silent or void DUT)
  // is.
  const int rc = rig.wait(120s);
  std::ifstream report_in(dir + "/rig.json");
  const json r = json::parse(report_in);
  const std::string reason = r["verdict"]["reason"].get<std::string>();
  ASSERT_TRUE(rc == 0 || (rc == 1 && reason == "criterion failed") ||
              (rc == 3 && reason == "not judged"))
      << "exit " << rc << " (" << reason << ")\n"
      << hil::test::read_file(dir + "/rig.log");
  const long tid = r["rig"]["loop_thread_id"].get<long>();
  ASSERT_GT(tid, 0);
  ASSERT_GT(r["telemetry"]["published"].get<uint64_t>(), 0u) << "telemetry must be on";
  ASSERT_GT(r["dut_latency"]["actuator_frames"].get<uint64_t>(), 0u) << "the DUT must answer";
  // Every [[event]] of the file started (one per fault kind; link_garbage twice).
  const std::string events =
      hil::test::read_file(HIL_SOURCE_DIR "/tests/e2e/data/every_fault_kind.toml");
  uint64_t declared = 0;
  for (auto at = events.find("[[event]]"); at != std::string::npos;
       at = events.find("[[event]]", at + 1))
    ++declared;
  ASSERT_EQ(declared, 26u) << "every_fault_kind.toml: one event per fault kind";
  ASSERT_EQ(r["event_counts"]["fault_start"].get<uint64_t>(), declared) << "every fault kind ran";
  ASSERT_GT(r["injected_link_faults"]["corrupted"].get<uint64_t>(), 0u);

  // strace -ff: one file per thread, named by TID.
  std::ifstream trace(dir + "/trace." + std::to_string(tid));
  ASSERT_TRUE(trace) << "no trace for the loop thread " << tid;
  std::vector<std::string> calls;
  for (std::string line; std::getline(trace, line);) {
    const auto paren = line.find('(');
    if (paren == std::string::npos || line.rfind("+++", 0) == 0) continue;
    calls.push_back(line.substr(0, paren));
  }
  // Start-up ends at the first sleep until a release; shutdown begins after the last one.
  std::size_t first = calls.size(), last = 0;
  for (std::size_t i = 0; i < calls.size(); ++i) {
    if (calls[i] == "clock_nanosleep") {
      first = std::min(first, i);
      last = i;
    }
  }
  ASSERT_LT(first, last) << "the loop never slept: not the loop thread?";
  std::map<std::string, uint64_t> in_loop;
  for (std::size_t i = first; i <= last; ++i) ++in_loop[calls[i]];
  std::set<std::string> allowed = {"clock_nanosleep", "read", "write"};
#if defined(__SANITIZE_ADDRESS__)
  // The ASan runtime probes memory through a pipe (pipe2 + write + close) in some of its checks:
  // its calls, not the rig's; the plain build allows none of them.
  allowed.insert({"pipe2", "close"});
#endif
  std::ostringstream seen;
  for (const auto& [name, n] : in_loop) seen << name << " x" << n << "\n";
  for (const auto& [name, n] : in_loop) {
    EXPECT_TRUE(allowed.count(name)) << "loop thread called " << name << " after start-up\n"
                                     << seen.str();
  }
  for (const auto& c : calls) EXPECT_NE(c, "futex") << seen.str();
  EXPECT_GT(in_loop["clock_nanosleep"], 1000u);
  EXPECT_GT(in_loop["write"], 100u) << "sensor frames go out through write(2)";

  // The cyclictest-format histogram holds every cycle, with cyclictest's min/max (whole µs).
  std::ifstream hist(dir + "/wakeup.hist");
  ASSERT_TRUE(hist);
  const hil::rt::ParsedHistogram h = hil::rt::read_cyclictest_histogram(hist, "wakeup.hist");
  uint64_t total = h.overflow;
  for (const uint64_t n : h.bins) total += n;
  EXPECT_EQ(total, r["loop"]["cycles"].get<uint64_t>());
  EXPECT_EQ(h.bins.size(), 10'000u);
  EXPECT_EQ(h.max_us, static_cast<int64_t>(r["loop"]["wakeup_latency"]["max_us"].get<double>()));
  EXPECT_EQ(h.min_us, static_cast<int64_t>(r["loop"]["wakeup_latency"]["min_us"].get<double>()));
}

}  // namespace
