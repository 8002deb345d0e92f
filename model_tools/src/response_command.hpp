#pragma once
// hil-model response: impulse and step responses of a plant's linearisation or of a transfer
// function, open loop or closed with a PID, continuous or sampled.
#include <CLI/CLI.hpp>
#include <string>

#include "cli_common.hpp"
#include "hil/fw/tustin_pid.hpp"

namespace hil::model::cli {

struct ResponseArgs {
  PlantSource plant;
  MatrixSource m;
  std::string output;              // with --plant: the state that is y
  std::string input = "impulse";   // impulse | step
  std::string controller = "pid";  // the only one so far
  // fw::TustinPidConfig's defaults: the paper's Kp 109, Ki 3600, Kd 0.471.
  double kp = fw::TustinPidConfig{}.kp;
  double ki = fw::TustinPidConfig{}.ki;
  double kd = fw::TustinPidConfig{}.kd;
  double ts_s = 0.0;  // 0 = continuous loop
  bool open_loop = false;
  double duration_s = 2.0;
  double dt_s = 1e-5;
  double settle_band = 0.02;
  std::string csv_path;
};

CLI::App* add_response_command(CLI::App& app, ResponseArgs& a, bool& as_json);
CommandOutput run_response(const ResponseArgs& a);

}  // namespace hil::model::cli
