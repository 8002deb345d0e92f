#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>

#include "hil/soak/soak_config.hpp"
#include "process.hpp"

using namespace hil::soak;

namespace {

std::string write(const std::string& text) {
  const std::string path = hil::test::make_temp_dir() + "/soak.toml";
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  try {
    load_soak_config(write(text));
  } catch (const SoakConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SoakConfig, ReadsEveryKey) {
  const auto c = load_soak_config(
      write("[run]\nduration_s = 120\nsample_interval_s = 2\nrig_args = [\"--plant\", \"rwp\"]\n"
            "[analysis]\nwarmup_s = 10\ninterval_s = 30\nnote = \"loaded\"\n"
            "[thresholds]\nrss_slope_kib_per_h_max = 100\nrequire_clean_exit = false\n"));
  EXPECT_EQ(c.run.duration_s, 120);
  EXPECT_EQ(c.run.sample_interval_s, 2);
  ASSERT_EQ(c.run.rig_args.size(), 2u);
  EXPECT_EQ(c.analysis.warmup_s, 10);
  EXPECT_EQ(c.analysis.note, "loaded");
  EXPECT_EQ(c.thresholds.rss_slope_kib_per_h_max, 100);
  EXPECT_FALSE(c.thresholds.fd_growth_max.has_value());
  EXPECT_FALSE(c.thresholds.require_clean_exit);
}

// The DUT link, spelled as hil-rig's options; a serial link needs its tty, a baud must be one the
// rig can set.
TEST(SoakConfig, TheLinkIsAPtyASerialDeviceOrACanInterface) {
  const auto pty = load_soak_config(write("[run]\nduration_s = 60\n"));
  EXPECT_EQ(pty.run.link, "pty");
  const auto serial = load_soak_config(
      write("[run]\nlink = \"serial\"\ndevice = \"/dev/ttyUSB0\"\nbaud = 460800\n"));
  EXPECT_EQ(serial.run.link, "serial");
  EXPECT_EQ(serial.run.device, "/dev/ttyUSB0");
  EXPECT_EQ(serial.run.baud, 460800);
  const auto can = load_soak_config(write("[run]\nlink = \"can\"\ncan_iface = \"can1\"\n"));
  EXPECT_EQ(can.run.can_iface, "can1");
  const std::string no_device = error_of("[run]\nlink = \"serial\"\n");
  EXPECT_NE(no_device.find("run.device: missing"), std::string::npos) << no_device;
  const std::string bad_link = error_of("[run]\nlink = \"usb\"\n");
  EXPECT_NE(bad_link.find("run.link"), std::string::npos) << bad_link;
  EXPECT_NE(bad_link.find("\"serial\""), std::string::npos) << bad_link;
  const std::string bad_baud = error_of("[run]\nlink = \"serial\"\ndevice = \"x\"\nbaud = 12345\n");
  EXPECT_NE(bad_baud.find("run.baud = 12345: not a supported rate; allowed 9600"),
            std::string::npos)
      << bad_baud;
}

TEST(SoakConfig, OutOfRangeNamesFileKeyAndRange) {
  const std::string e = error_of("[run]\nduration_s = 1\n");
  EXPECT_NE(e.find("soak.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("run.duration_s"), std::string::npos) << e;
  EXPECT_NE(e.find("[10, 1e7]"), std::string::npos) << e;
}

TEST(SoakConfig, UnknownKeyAndWrongTypeAreErrors) {
  EXPECT_NE(error_of("[thresholds]\nrss_slope_max = 1\n").find("thresholds.rss_slope_max"),
            std::string::npos);
  EXPECT_NE(error_of("[run]\nduration_s = \"long\"\n").find("run.duration_s"), std::string::npos);
  EXPECT_NE(error_of("[run]\nrig_args = [1, 2]\n").find("array of strings"), std::string::npos);
  EXPECT_NE(error_of("[run\n").find("line 1"), std::string::npos);
}

// Paths in a soak configuration are relative to the file's directory, whatever the working
// directory of hil-soak: run.dds_config, and {configdir} in rig_args / monitor_args / dut_cmd.
TEST(SoakConfig, RelativePathsAreRelativeToTheConfigFile) {
  const std::string dir = hil::test::make_temp_dir();
  std::ofstream(dir + "/dds.xml") << "<CycloneDDS/>\n";
  const std::string path = dir + "/soak.toml";
  std::ofstream(path) << "[run]\ndds_config = \"dds.xml\"\n"
                         "rig_args = [\"--plant-config\", \"{configdir}/plants/rwp.toml\"]\n"
                         "monitor_args = [\"--x\", \"{configdir}\"]\n"
                         "dut_cmd = \"{bindir}/hil-fw --device {tty} --log {configdir}/fw.log\"\n";
  const auto c = load_soak_config(path);
  EXPECT_EQ(c.run.dds_config, dir + "/dds.xml");
  ASSERT_EQ(c.run.rig_args.size(), 2u);
  EXPECT_EQ(c.run.rig_args[1], dir + "/plants/rwp.toml");
  EXPECT_EQ(c.run.monitor_args[1], dir);
  EXPECT_EQ(c.run.dut_cmd, "{bindir}/hil-fw --device {tty} --log " + dir + "/fw.log");
}

TEST(SoakConfig, AMissingDdsConfigNamesTheFileKeyAndTheRule) {
  const std::string e = error_of("[run]\ndds_config = \"nowhere.xml\"\n");
  EXPECT_NE(e.find("soak.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("run.dds_config"), std::string::npos) << e;
  EXPECT_NE(e.find("/nowhere.xml"), std::string::npos) << e;
  EXPECT_NE(e.find("relative to the directory of"), std::string::npos) << e;
}

// Found by fuzz_toml_soak in CI: a file name longer than NAME_MAX made std::filesystem throw
// filesystem_error (ENAMETOOLONG) out of the loader instead of a SoakConfigError naming the key.
TEST(SoakConfig, AFileNameTooLongIsAnErrorOfTheKey) {
  const std::string e = error_of("[run]\ndds_config = \"/tmp/" + std::string(300, 'x') + "\"\n");
  EXPECT_NE(e.find("run.dds_config"), std::string::npos) << e;
  EXPECT_NE(e.find("too long"), std::string::npos) << e;
  EXPECT_NE(error_of("[run]\ndds_config = \"/tmp\"\n").find("not a regular file"),
            std::string::npos);
}

// The shipped soak configurations refer only to files in the repository (issue 15: soak-ci.toml
// pointed at ../shared/docs/platform-notes.md, soak-2h-vm.toml at /work/soak-2h-c/...). Every
// path-like word of the file (comments included) that is relative must name an existing file
// inside the repository, resolved against config/ (the loader's rule); absolute ones may only be
// the installed locations of docs/deployment.md.
TEST(SoakConfig, ShippedSoakConfigsReferOnlyToFilesInTheRepository) {
  namespace fs = std::filesystem;
  const fs::path repo = fs::weakly_canonical(HIL_SOURCE_DIR);
  const fs::path config_dir = repo / "config";
  for (const char* name : {"soak-ci.toml", "soak-2h-vm.toml", "soak-example.toml"}) {
    const std::string path = (config_dir / name).string();
    const SoakConfig c = load_soak_config(path);  // also checks run.dds_config exists
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto is_path_char = [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) ||
             std::string_view("_./{}-").find(ch) != std::string_view::npos;
    };
    std::size_t checked = 0;
    for (std::size_t i = 0; i < text.size();) {
      if (!is_path_char(text[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < text.size() && is_path_char(text[j])) ++j;
      std::string word = text.substr(i, j - i);
      i = j;
      while (!word.empty() && word.back() == '.') word.pop_back();  // end of a sentence
      const bool file_like =
          word.find('/') != std::string::npos &&
          (word.ends_with(".md") || word.ends_with(".toml") || word.ends_with(".xml") ||
           word.ends_with(".txt") || word.ends_with(".cpp"));
      if (!file_like) continue;
      if (word.starts_with("/usr/share/hil-rig/") || word.starts_with("/etc/hil-rig/")) continue;
      EXPECT_FALSE(word.starts_with("/")) << name << ": absolute path outside the repo: " << word;
      if (word.starts_with("{configdir}/")) word = word.substr(std::string("{configdir}/").size());
      const fs::path p = fs::weakly_canonical(config_dir / word);
      EXPECT_TRUE(fs::exists(p)) << name << ": " << word << " (resolved against config/): " << p;
      const auto rel = p.lexically_relative(repo).string();
      EXPECT_FALSE(rel.empty() || rel.starts_with("..")) << name << ": outside the repo: " << word;
      ++checked;
    }
    for (const auto& a : c.run.rig_args) {
      if (a.find('/') != std::string::npos) {
        EXPECT_TRUE(fs::exists(a)) << name << ": rig_args: " << a;
      }
    }
    if (std::string(name) != "soak-example.toml") {
      EXPECT_GT(checked, 0u) << name;
    }
  }
}

// Issue 15 (fuzzing): inputs that broke a header-only toml++ 3.3.0 with assertions; with the
// shipped library they are a syntax error naming the file (tests/rt has the details).
TEST(SoakConfig, InputsThatBrokeHeaderOnlyTomlPlusPlusNameTheFile) {
  for (const std::string& text : {std::string("\xCA\xA4"), std::string("[\n")}) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("soak.toml: line 1, column "), std::string::npos) << e;
    EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
  }
}
