#pragma once
// `hil-rig selftest`'s command line (link_selftest.hpp has the check).
#include <CLI/CLI.hpp>

#include "hil/rig/link_selftest.hpp"

namespace hil::rig {

CLI::App* add_selftest_command(CLI::App& app, SelftestOptions& options);
int selftest_main(const SelftestOptions& options);

}  // namespace hil::rig
