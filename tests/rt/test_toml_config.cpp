// hil::rt::ConfigError and the strict TOML readers: one wording for every configuration error.
#include "hil/rt/toml_config.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using hil::rt::ConfigError;
using hil::rt::config::Range;
using hil::rt::config::SectionKeys;
using hil::rt::config::TomlReader;

std::string write(const std::string& name, const std::string& text) {
  std::string dir = "/tmp/hil-config-XXXXXX";
  if (mkdtemp(dir.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The ConfigError that f throws (fails the test if it throws nothing).
template <class F>
ConfigError error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", "", "");
}

constexpr std::string_view kRunKeys[] = {"duration_s", "count", "mode", "args", "strict"};
constexpr SectionKeys kSchema[] = {{"run", kRunKeys}};

struct Doc {
  std::string path;
  toml::table root;
  explicit Doc(const std::string& text)
      : path(write("c.toml", text)), root(hil::rt::config::parse_file(path)) {}
  TomlReader reader() const { return TomlReader(path, root); }
};

TEST(TomlConfig, NumberIsRangeCheckedAndRejectsNanAndInf) {
  const Doc ok("[run]\nduration_s = 30\n");
  EXPECT_EQ(ok.reader().number("run.duration_s", Range::closed(0, 1e7)), 30.0);
  EXPECT_EQ(ok.reader().number("run.absent", Range::closed(0, 1e7)), std::nullopt);
  for (const std::string v : {"nan", "inf", "-inf", "2e7", "-1"}) {
    const Doc d("[run]\nduration_s = " + v + "\n");
    const auto e = error_of([&] { d.reader().number("run.duration_s", Range::closed(0, 1e7)); });
    EXPECT_EQ(std::string(e.what()),
              d.path + ": run.duration_s = " + v + ": out of range; allowed [0, 1e7]");
    EXPECT_EQ(e.file(), d.path);
    EXPECT_EQ(e.key(), "run.duration_s");
    EXPECT_EQ(e.value(), v);
    EXPECT_EQ(e.expected(), "number");
    EXPECT_EQ(e.range(), "[0, 1e7]");
  }
}

TEST(TomlConfig, WrongTypeAndMissingRequiredKey) {
  const Doc d("[run]\nduration_s = \"long\"\ncount = 1.5\n");
  EXPECT_EQ(std::string(error_of([&] {
                          d.reader().number("run.duration_s", Range::left_open(0, 10));
                        }).what()),
            d.path + ": run.duration_s = \"long\": wrong type (string); allowed number in (0, 10]");
  EXPECT_EQ(
      std::string(error_of([&] { d.reader().integer("run.count", Range::closed(0, 5)); }).what()),
      d.path + ": run.count = 1.5: wrong type (float); allowed integer in [0, 5]");
  EXPECT_EQ(std::string(error_of([&] {
                          d.reader().number("run.other", Range::closed(0, 5), true);
                        }).what()),
            d.path + ": run.other: missing required key; allowed [0, 5]");
}

TEST(TomlConfig, BooleanStringChoiceAndStrings) {
  const Doc d(
      "[run]\nstrict = 1\nmode = \"fast\"\nargs = [\"-a\", 2]\n[ok]\nmode = \"slow\"\n"
      "args = [\"-a\", \"-b\"]\nstrict = false\n");
  const TomlReader r = d.reader();
  constexpr std::string_view kModes[] = {"slow", "safe"};
  EXPECT_EQ(r.boolean("ok.strict"), false);
  EXPECT_EQ(r.choice("ok.mode", kModes), 0u);
  EXPECT_EQ(r.strings("ok.args"), (std::vector<std::string>{"-a", "-b"}));
  EXPECT_EQ(r.string("ok.mode"), "slow");
  EXPECT_EQ(std::string(error_of([&] { r.boolean("run.strict"); }).what()),
            d.path + ": run.strict = 1: wrong type (integer); allowed boolean true | false");
  EXPECT_EQ(std::string(error_of([&] { r.choice("run.mode", kModes); }).what()),
            d.path + ": run.mode = \"fast\": unknown value; allowed \"slow\" | \"safe\"");
  EXPECT_EQ(std::string(error_of([&] { r.strings("run.args"); }).what()),
            d.path +
                ": run.args = <array>: wrong type (array element integer); allowed array of "
                "strings");
  EXPECT_EQ(std::string(error_of([&] { r.string("run.strict"); }).what()),
            d.path + ": run.strict = 1: wrong type (integer); allowed string");
}

TEST(TomlConfig, UnknownSectionsAndKeysAreRejected) {
  const std::string_view free_text[] = {"description"};
  const Doc key("[run]\nduraton_s = 3\n");
  EXPECT_EQ(std::string(error_of([&] { key.reader().reject_unknown(kSchema); }).what()),
            key.path +
                ": run.duraton_s: unknown key; allowed keys in [run]: duration_s, count, mode, "
                "args, strict");
  const Doc section("[runn]\nx = 1\n");
  EXPECT_EQ(
      std::string(error_of([&] { section.reader().reject_unknown(kSchema, free_text); }).what()),
      section.path + ": runn: unknown section; allowed [run], description");
  const Doc not_table("run = 3\n");
  EXPECT_EQ(std::string(error_of([&] { not_table.reader().reject_unknown(kSchema); }).what()),
            not_table.path + ": run = 3: wrong type (integer); allowed table [run]");
  const Doc description("description = \"a preset\"\n[run]\nduration_s = 1\n");
  EXPECT_NO_THROW(description.reader().reject_unknown(kSchema, free_text));
  const Doc bad_description("description = 3\n");
  EXPECT_THROW(bad_description.reader().reject_unknown(kSchema, free_text), ConfigError);
}

TEST(TomlConfig, FileProblemsNameTheFile) {
  const std::string path = write("s.toml", "[run]\nduration_s = = 3\n");
  const auto syntax = error_of([&] { hil::rt::config::parse_file(path); });
  EXPECT_EQ(std::string(syntax.what()).rfind(path + ": line 2, column ", 0), 0u) << syntax.what();
  EXPECT_NE(std::string(syntax.what()).find("TOML syntax error: "), std::string::npos);
  EXPECT_EQ(syntax.key(), "");
  EXPECT_EQ(std::string(error_of([&] { hil::rt::config::parse_file(path + ".missing"); }).what()),
            path + ".missing: cannot open file: does not exist; allowed a readable TOML file");
}

// CLI11's own --config errors, raised by a real CLI::App, come out in the same wording.
class CliConfig : public ::testing::Test {
 protected:
  // The same file for every call, so path_ is known before error_for() runs.
  std::string error_for(const std::string& text) {
    std::ofstream(path_) << text;
    CLI::App app{"test"};
    double duration_s = 1;
    int count = 0;
    std::string link;
    app.set_config("--config");
    app.allow_config_extras(false);
    app.add_option("--duration", duration_s)->check(CLI::Range(0.0, 1e6));
    app.add_option("--count", count);
    app.add_option("--link", link)->check(CLI::IsMember({"pty", "serial"}));
    const std::vector<std::string> keys{"duration", "count", "link"};
    std::vector<std::string> args{"test", "--config", path_};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    try {
      app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ParseError& e) {
      return hil::rt::config::config_error_from_cli(path_, e.what(), keys).what();
    }
    return "";
  }
  std::string path_ = write("rig.toml", "");
};

TEST_F(CliConfig, UnknownKeyAndSection) {
  EXPECT_EQ(error_for("durration = 3\n"),
            path_ + ": durration: unknown key; allowed keys: duration, count, link");
  EXPECT_EQ(error_for("[motor]\nkp = 3\n"),
            path_ + ": motor: unknown section; allowed keys: duration, count, link");
}

TEST_F(CliConfig, BadValues) {
  EXPECT_EQ(error_for("duration = 2e7\n"),
            path_ + ": duration = 2e7: out of range; allowed [0, 1e6]");
  EXPECT_EQ(error_for("duration = \"abc\"\n"),
            path_ + ": duration = abc: wrong type (not a number); allowed number in [0, 1e6]");
  EXPECT_EQ(error_for("link = \"usb\"\n"),
            path_ + ": link = usb: unknown value; allowed \"pty\" | \"serial\"");
  EXPECT_EQ(error_for("count = 1.5\n"), path_ + ": count = 1.5: wrong type (cannot convert)");
  EXPECT_EQ(error_for("duration = 3\n"), "");
}

TEST_F(CliConfig, UnterminatedString) {
  EXPECT_EQ(error_for("link = \"pty\n"),
            path_ + ": link = \"pty: unterminated string; allowed \"pty\" | \"serial\"");
  EXPECT_EQ(error_for("duration = \"12\n"),
            path_ + ": duration = \"12: unterminated string; allowed number in [0, 1e6]");
}

TEST(CliConfigText, MissingFileAndUnknownMessages) {
  EXPECT_EQ(std::string(hil::rt::config::config_error_from_cli("x.toml",
                                                               "x.toml was not readable (missing?)")
                            .what()),
            "x.toml: cannot open file: does not exist or not readable; allowed a readable TOML "
            "file");
  EXPECT_EQ(std::string(hil::rt::config::config_error_from_cli("x.toml", "something odd").what()),
            "x.toml: something odd");
}

}  // namespace

// Issue 15 (fuzzing): two inputs on which Debian's toml++ 3.3.0 misbehaves in a header-only build
// with assertions (TOML_UNREACHABLE on "\xCA\xA4", U+02A4 as a bare key start; a debug assertion
// on "[\n"). The shipped shared library gives a clean parse error; through parse_file, which every
// TOML reader of the rig uses, both are a ConfigError naming the file and the position.
TEST(TomlConfig, InputsThatBrokeHeaderOnlyTomlPlusPlusAreSyntaxErrors) {
  for (const std::string& text : {std::string("\xCA\xA4"), std::string("[\n")}) {
    const std::string path = write("fuzz.toml", text);
    const auto e = error_of([&] { hil::rt::config::parse_file(path); });
    EXPECT_EQ(std::string(e.what()).rfind(path + ": line 1, column ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("TOML syntax error: "), std::string::npos) << e.what();
  }
}
