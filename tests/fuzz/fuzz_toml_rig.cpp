// hil-rig's --config file (CLI11's TOML reader over the rig's options, as hil_rig_main.cpp sets
// it up): a CLI::ParseError is the documented outcome, translated by config_error_from_cli into
// the one wording naming the file; check_rig_options then judges what was accepted.
#include <CLI/CLI.hpp>
#include <exception>
#include <string>
#include <typeinfo>

#include "fuzz_support.hpp"
#include "hil/rig/rig_options.hpp"
#include "hil/rt/toml_config.hpp"

namespace {

// One app for every input: building CLI11's ~60 options per input made this harness ~10 times
// slower than the rest. CLI11 clears an app's results at each parse; the options' targets are
// reset here by assigning a fresh RigOptions (the bindings refer to `opt`, whose address stays).
struct RigCli {
  CLI::App app{"hil-rig"};
  hil::rig::RigOptions opt;
  RigCli() {
    hil::rig::add_rig_options(app, opt);
    app.set_config("--config", "", "options file");
    app.allow_config_extras(CLI::config_extras_mode::error);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static hil::fuzz::MemFile file("rig.toml");
  static RigCli cli;
  const std::string& path = file.write(hil::fuzz::as_text(data, size));
  cli.opt = hil::rig::RigOptions{};
  CLI::App& app = cli.app;
  hil::rig::RigOptions& opt = cli.opt;
  std::string arg0 = "hil-rig", arg1 = "--config", arg2 = path;
  char* argv[] = {arg0.data(), arg1.data(), arg2.data()};
  try {
    app.parse(3, argv);
    (void)hil::rig::check_rig_options(opt);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0) {
      hil::fuzz::expect_names(hil::rt::config::config_error_from_cli(path, e.what()), path);
    }
  } catch (const std::exception& e) {
    hil::fuzz::finding(std::string("not a CLI::ParseError: ") + typeid(e).name() + ": " + e.what());
  }
  return 0;
}
