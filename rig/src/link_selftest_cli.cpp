// `hil-rig selftest`: its options and its main; the check itself is in link_selftest.cpp.
#include <CLI/CLI.hpp>
#include <iostream>

#include <spdlog/spdlog.h>

#include "hil/link/link_cli.hpp"
#include "hil/rig/link_selftest.hpp"
#include "hil/rig/link_selftest_cli.hpp"
#include "hil/rt/cli_parse.hpp"
#include "hil/rt/exit_codes.hpp"
#include "hil/rt/exit_for_exception.hpp"
#include "hil/rt/output_file.hpp"

namespace hil::rig {

CLI::App* add_selftest_command(CLI::App& app, SelftestOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "selftest",
      "check a serial adapter with a loopback plug (TX wired to RX) before a campaign: echo "
      "round trip, frames lost or changed, burst throughput against the baud, FTDI "
      "latency_timer (docs/bring-up.md)");
  cmd->option_defaults()->always_capture_default();
  link::add_link_options(*cmd, o.link, {link::LinkKind::kSerial});
  cmd->add_option("--count", o.count, "frames sent one at a time, each waiting for its echo")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--timeout-ms", o.timeout_ms, "how long each frame waits for its echo, ms")
      ->check(rt::finite_range(1.0, 60000.0, "ms"));
  cmd->add_option("--burst", o.burst, "frames sent back to back for the throughput (0: none)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--report-json", o.report_json, "also write the result as JSON to this file");
  return cmd;
}

int selftest_main(const SelftestOptions& o) {
  if (o.link.device.empty()) {
    std::cerr << "hil-rig selftest: --device: missing; allowed the serial adapter's tty "
                 "(e.g. /dev/ttyUSB0) with TX wired to RX\n";
    return rt::kExitUsage;
  }
  rt::StopSignals stop;  // before any thread: a Ctrl-C ends the check with exit 130
  try {
    rt::OutputFile report_out("--report-json", o.report_json);  // checked before the check
    const SelftestResult r = run_selftest(o, stop);
    std::cout << selftest_to_text(r);
    if (report_out.is_open()) {
      report_out.stream() << selftest_to_json(r).dump(2) << "\n";
      report_out.close();
    }
    return selftest_exit_code(r);
  } catch (const std::exception& e) {
    spdlog::error("selftest: {}", e.what());
    return rt::exit_code_for(e);
  }
}

}  // namespace hil::rig
