#pragma once
// What the hil-model subcommands share: where a system comes from (a plant preset, matrices, or a
// transfer function on the command line), their options, and how results are printed.
#include <CLI/CLI.hpp>
#include <complex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hil/model/state_space.hpp"
#include "hil/model/transfer_function.hpp"

namespace hil::model::cli {

struct PlantSource {
  std::string plant;
  std::string preset;
  std::string x0, u0;
  std::string states;  // keep only these state indices or names ("0,1,3")
  double input_scale = 1.0;
  bool same_duty = false;  // every actuator takes one duty: B's columns summed into one
};

struct MatrixSource {
  std::string A, B, C, D, num, den;
};

// What a subcommand prints: `json_out` with --json, else `text`.
struct CommandOutput {
  nlohmann::json json_out;
  std::string text;
};

struct Linearised {
  StateSpace sys;
  std::vector<std::string> state_names;
  double max_error = 0.0;
  double relative_step = 0.0;
  std::string plant;
};

nlohmann::json to_json(const Eigen::MatrixXd& m);
nlohmann::json to_json(const std::vector<std::complex<double>>& v);
std::string text(const Eigen::MatrixXd& m);
// "c0 x^n + c1 x^(n-1) + ..." for descending coefficients.
std::string poly_text(const std::vector<double>& c, const char* var);
std::vector<double> to_std(const Eigen::VectorXd& v);

void add_plant_options(CLI::App* app, PlantSource& p);
void add_matrix_options(CLI::App* app, MatrixSource& m, bool with_cd, bool with_tf);

// A, B of the plant at its operating point, reduced to --states, B divided by --input-scale.
Linearised linearise_plant(const PlantSource& src);
// A, B (and C, D) from the command line, from num/den, or from a plant (its output state in C).
StateSpace system_from(const MatrixSource& m, const PlantSource& p, const std::string& output,
                       std::vector<std::string>* names, nlohmann::json* info);

nlohmann::json tf_json(const TransferFunction& tf);
std::string tf_text(const TransferFunction& tf);

}  // namespace hil::model::cli
