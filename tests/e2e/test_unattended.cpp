// Issue 15, fit for unattended use: no program waits forever for a peer that never comes, and a
// bad output path stops a program before it starts, naming the option, the path and the errno
// (a report lost after a long run was the old behaviour).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "e2e_support.hpp"
#include "process.hpp"
#include "rig_verdict.hpp"

namespace {

using hil::test::Process;
using namespace std::chrono_literals;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A pty whose master nobody reads or writes: a device where no rig ever speaks.
struct SilentPty {
  SilentPty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master >= 0 && grantpt(master) == 0 && unlockpt(master) == 0) slave = ptsname(master);
  }
  ~SilentPty() {
    if (master >= 0) close(master);
  }
  SilentPty(const SilentPty&) = delete;
  SilentPty& operator=(const SilentPty&) = delete;
  int master = -1;
  std::string slave;
};

// Without --start-timeout hil-fw waited forever without a word (--rig-timeout only runs once the
// rig has spoken).
TEST(Unattended, FirmwareGivesUpOnARigThatNeverSpeaks) {
  SilentPty pty;
  ASSERT_FALSE(pty.slave.empty());
  const std::string dir = hil::test::make_temp_dir();
  Process fw({HIL_FW, "--device", pty.slave, "--priority", "0", "--start-timeout", "1"},
             dir + "/fw.log");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(fw.wait(10s), 5) << hil::test::read_file(dir + "/fw.log");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
  const std::string log = hil::test::read_file(dir + "/fw.log");
  EXPECT_TRUE(contains(log, "no frame from the rig on " + pty.slave)) << log;
  EXPECT_TRUE(contains(log, "--start-timeout 1.0 s")) << log;
}

// hil-rig opened --histogram-file only after the run, so a bad path cost the histogram of the
// whole run; --report-json was opened first but its message had no errno. Both now stop the rig
// before the DUT starts, with exit 2.
TEST(Unattended, RigWithABadOutputPathStopsBeforeTheDutStarts) {
  for (const char* option : {"--report-json", "--histogram-file"}) {
    SCOPED_TRACE(option);
    const std::string dir = hil::test::make_temp_dir();
    const std::string marker = dir + "/dut-started";
    Process rig(
        {HIL_RIG, "--rig-name", "unattended-out", "--link", "pty", "--dut-cmd", "touch " + marker,
         "--duration", "1", "--no-telemetry", option, dir + "/no-such-dir/out"},
        dir + "/rig.log");
    EXPECT_EQ(rig.wait(20s), 2);
    const std::string log = hil::test::read_file(dir + "/rig.log");
    EXPECT_TRUE(contains(log, std::string(option) + " " + dir +
                                  "/no-such-dir/out: cannot open for writing: No such file or "
                                  "directory"))
        << log;
    EXPECT_NE(access(marker.c_str(), F_OK), 0) << "the DUT was started";
  }
}

// bench-timing --report-json /proc/b.json wrote nothing; it must stop before measuring, exit 2.
TEST(Unattended, BenchTimingWithABadReportPathStopsBeforeMeasuring) {
  const std::string dir = hil::test::make_temp_dir();
  Process bench({HIL_RIG, "bench-timing", "--seconds", "1", "--rounds", "1", "--report-json",
                 "/proc/hil-bench.json"},
                dir + "/bench.log");
  EXPECT_EQ(bench.wait(20s), 2);
  const std::string log = hil::test::read_file(dir + "/bench.log");
  EXPECT_TRUE(contains(log, "--report-json /proc/hil-bench.json: cannot open for writing: "))
      << log;
  EXPECT_FALSE(contains(log, "cyclictest")) << "it measured before failing:\n" << log;
}

TEST(Unattended, MonitorWithABadReportPathStopsAtStartUp) {
  const std::string dir = hil::test::make_temp_dir();
  Process monitor({HIL_MONITOR, "--rig", "unattended-none", "--duration", "30", "--report-json",
                   dir + "/no-such-dir/m.json"},
                  dir + "/monitor.log");
  EXPECT_EQ(monitor.wait(10s), 2);
  const std::string log = hil::test::read_file(dir + "/monitor.log");
  EXPECT_TRUE(contains(log, "--report-json " + dir +
                                "/no-such-dir/m.json: cannot open for writing: No such file or "
                                "directory"))
      << log;
}

// --duration 1e-9 ran, logged "run did not finish in time" and exited 0 (later 6).
TEST(Unattended, RigRefusesARunShorterThanOneSensorPeriod) {
  const std::string dir = hil::test::make_temp_dir();
  Process rig({HIL_RIG, "--duration", "1e-9", "--link", "pty", "--no-telemetry"}, dir + "/rig.log");
  EXPECT_EQ(rig.wait(10s), 2);
  const std::string log = hil::test::read_file(dir + "/rig.log");
  EXPECT_TRUE(contains(log, "--duration 1e-09 is shorter than one sensor period")) << log;
  EXPECT_TRUE(contains(log, "allowed 0 (until SIGINT/SIGTERM) or [0.001, 1e7]")) << log;
}

// Issue 13: a preset of one plant given to another is exit 2 from hil-rig, its bench-timing and
// hil-fw, naming the key, the plant it was loaded as and the plant it is for. All three exited 6
// (a runtime error) here.
TEST(Unattended, APresetOfAnotherPlantIsRefusedNamingBothPlants) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string cart = HIL_SOURCE_DIR "/config/plants/cart_pendulum.toml";
  Process rig({HIL_RIG, "--plant", "rwp", "--plant-config", cart, "--link", "pty", "--no-telemetry",
               "--duration", "1"},
              dir + "/rig.log");
  EXPECT_EQ(rig.wait(10s), 2);
  const std::string rig_log = hil::test::read_file(dir + "/rig.log");
  EXPECT_TRUE(contains(rig_log, cart + ": angle_sensor: unknown section")) << rig_log;
  EXPECT_TRUE(contains(rig_log, "as a preset of plant \"rwp\"")) << rig_log;
  EXPECT_TRUE(contains(rig_log, "give --plant cart_pendulum")) << rig_log;
  EXPECT_FALSE(contains(rig_log, "DUT started")) << rig_log;

  Process bench({HIL_RIG, "--plant", "rwp", "--plant-config", cart, "bench-timing", "--seconds",
                 "1", "--rounds", "1"},
                dir + "/bench.log");
  EXPECT_EQ(bench.wait(30s), 2) << hil::test::read_file(dir + "/bench.log");

  const std::string robot = HIL_SOURCE_DIR "/config/plants/two_wheeled_robot.toml";
  Process fw({HIL_FW, "--plant", "rwp", "--plant-config", robot, "--device", "/dev/null"},
             dir + "/fw.log");
  EXPECT_EQ(fw.wait(10s), 2);
  const std::string fw_log = hil::test::read_file(dir + "/fw.log");
  EXPECT_TRUE(contains(fw_log, "it is a preset of plant \"two_wheeled_robot\"")) << fw_log;
}

// CLI11 took `dut-cmd = "hil-fw --device {tty}` (no closing quote) as the rest of the line and
// ran; the file is now read as TOML first.
TEST(Unattended, RigConfigWithAnUnterminatedStringIsRefusedNamingLineAndColumn) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string config = dir + "/rig.toml";
  {
    std::FILE* f = std::fopen(config.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("duration = 1\ndut-cmd = \"hil-fw --device {tty}\n", f);
    std::fclose(f);
  }
  Process rig({HIL_RIG, "--config", config, "--no-telemetry", "--link", "pty"}, dir + "/rig.log");
  EXPECT_EQ(rig.wait(10s), 2);
  const std::string log = hil::test::read_file(dir + "/rig.log");
  EXPECT_TRUE(contains(log, config + ": line 2, column ")) << log;
  EXPECT_TRUE(contains(log, "TOML syntax error")) << log;
}

// The example carried only install paths (@HIL_DATADIR@ -> /usr/local/...): the build tree has its
// own copy with its paths, and it runs as it is.
TEST(Unattended, RigExampleConfigRunsFromTheBuildTree) {
  const std::string dir = hil::test::make_temp_dir();
  Process rig({HIL_RIG, "--config", HIL_BINARY_DIR "/config/rig-example.toml", "--rig-name",
               "unattended-example", "--duration", "3", "--report-json", dir + "/rig.json"},
              dir + "/rig.log");
  const int rc = rig.wait(30s);
  EXPECT_TRUE(hil::test::verdict_not_about_the_plant(rc, hil::test::load_json(dir + "/rig.json")))
      << hil::test::read_file(dir + "/rig.log");
  // The reference firmware the example names (build/bin/hil-fw) ran and answered.
  const std::string report = hil::test::read_file(dir + "/rig.json");
  EXPECT_TRUE(contains(report, "\"actuator_frames\"")) << report;
  EXPECT_FALSE(contains(report, "\"actuator_frames\": 0,")) << report;
}

}  // namespace
