#pragma once
// hil-model identify: ARX / ARMAX from input-output data in a CSV (identification.hpp).
#include <CLI/CLI.hpp>
#include <string>

#include "cli_common.hpp"
#include "hil/model/identification.hpp"
#include "hil/model/io_data.hpp"

namespace hil::model::cli {

struct IdentifyArgs {
  std::string data_file;
  IoCsvOptions csv;
  std::string model = "arx";
  std::string na = "2", nb = "2", nc = "0", nk = "1";  // N or FIRST:LAST
  std::size_t estimation_samples = 0;                  // 0: the first two thirds
  std::size_t validation_samples = 0;                  // 0: all the rest
  bool remove_mean = false, detrend = false;
  IdentifyRequest request;
};

CLI::App* add_identify_command(CLI::App& app, IdentifyArgs& a, bool& as_json);
CommandOutput run_identify(IdentifyArgs a);

}  // namespace hil::model::cli
