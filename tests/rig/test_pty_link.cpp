// --pty-link: what is at the path belongs to the user (issue 15: a plant TOML placed there
// vanished). Only nothing, or a dangling link into /dev/pts left by a rig that died, is replaced.
#include "hil/rig/pty_link.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "process.hpp"

namespace {

namespace fs = std::filesystem;
using hil::rig::pty_link_problem;
using hil::rig::PtyLink;

TEST(PtyLink, ARegularFileIsRefusedAndKept) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string path = dir + "/rwp.toml";
  std::ofstream(path) << "plant = \"rwp\"\n";
  EXPECT_EQ(pty_link_problem(path),
            "--pty-link " + path + ": a file is there; the rig never replaces it");
  EXPECT_THROW(PtyLink(path, "/dev/pts/0"), std::runtime_error);
  EXPECT_EQ(hil::test::read_file(path), "plant = \"rwp\"\n");
  fs::remove_all(dir);
}

TEST(PtyLink, ADirectoryOrAForeignSymlinkIsRefusedAndKept) {
  const std::string dir = hil::test::make_temp_dir();
  fs::create_directory(dir + "/empty");
  EXPECT_NE(pty_link_problem(dir + "/empty").find("a directory is there"), std::string::npos);
  fs::create_symlink(dir + "/empty", dir + "/link");
  EXPECT_NE(pty_link_problem(dir + "/link").find("a symlink to " + dir + "/empty is there"),
            std::string::npos);
  EXPECT_THROW(PtyLink(dir + "/link", "/dev/pts/0"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(dir + "/empty"));
  EXPECT_EQ(fs::read_symlink(dir + "/link"), fs::path(dir + "/empty"));
  fs::remove_all(dir);
}

TEST(PtyLink, ADanglingPtsLinkIsReplacedAndOnlyOurLinkIsRemoved) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string path = dir + "/dut";
  fs::create_symlink("/dev/pts/987654", path);  // a rig that died
  EXPECT_EQ(pty_link_problem(path), "");
  {
    PtyLink link(path, "/dev/pts/0");
    EXPECT_EQ(fs::read_symlink(path), fs::path("/dev/pts/0"));
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(path)));
  // Replaced by the user while the rig ran: left alone.
  {
    PtyLink link(path, "/dev/pts/0");
    fs::remove(path);
    std::ofstream(path) << "mine\n";
  }
  EXPECT_EQ(hil::test::read_file(path), "mine\n");
  fs::remove_all(dir);
}

TEST(PtyLink, AMissingParentDirectoryIsNamed) {
  EXPECT_EQ(pty_link_problem("/nonexistent-dir-hil/dut"),
            "--pty-link /nonexistent-dir-hil/dut: /nonexistent-dir-hil is not a directory");
}

// The rig refuses before any work (exit 2) and the file survives.
TEST(PtyLink, HilRigRefusesAFileAtThePathBeforeItStarts) {
  const std::string dir = hil::test::make_temp_dir();
  const std::string path = dir + "/rwp.toml";
  std::ofstream(path) << "keep me\n";
  hil::test::Process rig(
      {HIL_RIG_EXE, "--link", "pty", "--pty-link", path, "--no-telemetry", "--duration", "1"},
      dir + "/rig.log");
  EXPECT_EQ(rig.wait(std::chrono::seconds(20)), 2) << hil::test::read_file(dir + "/rig.log");
  EXPECT_NE(hil::test::read_file(dir + "/rig.log").find("a file is there"), std::string::npos);
  EXPECT_EQ(hil::test::read_file(path), "keep me\n");
  fs::remove_all(dir);
}

}  // namespace
