// hil-model: offline model tools over the emulator's plants or over matrices given on the command
// line: linearize, c2d, lqr, tf, sim, response. --json prints one JSON object on stdout.
#include <CLI/CLI.hpp>
#include <complex>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "hil/model/c2d.hpp"
#include "hil/model/closed_loop_sim.hpp"
#include "hil/model/dlqr.hpp"
#include "hil/model/linearize.hpp"
#include "hil/model/state_space.hpp"
#include "hil/model/transfer_function.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rt/cli_parse.hpp"
#include "hil/rt/config_error.hpp"
#include "hil/rt/exit_for_exception.hpp"

#include "cli_common.hpp"
#include "identify_command.hpp"
#include "response_command.hpp"

namespace {

using hil::model::StateSpace;
using hil::model::cli::add_matrix_options;
using hil::model::cli::add_plant_options;
using hil::model::cli::CommandOutput;
using hil::model::cli::linearise_plant;
using hil::model::cli::MatrixSource;
using hil::model::cli::PlantSource;
using hil::model::cli::system_from;
using hil::model::cli::text;
using hil::model::cli::tf_json;
using hil::model::cli::tf_text;
using hil::model::cli::to_json;
using hil::model::cli::to_std;
using nlohmann::json;

struct C2dArgs {
  PlantSource plant;
  MatrixSource m;
  double ts_s = 0.0;
  std::string output;
};

struct LqrArgs {
  PlantSource plant;
  MatrixSource m;
  double ts_s = 0.0;
  std::string q_text, r_text = "1";
  bool already_discrete = false;
};

struct TfArgs {
  PlantSource plant;
  MatrixSource m;
  double ts_s = 0.0;
  std::string output;
  bool no_minimal = false;
};

struct SimArgs {
  PlantSource plant;
  hil::model::SimOptions sim_options;
  double control_period_s = 0.0;
  std::string controller;  // one of the plant's reference controllers; empty = its default
  std::string csv_path;
};

// Every subcommand's options, and which subcommand was given.
struct CommandLine {
  bool as_json = false;
  PlantSource lin_plant;
  C2dArgs c2d_args;
  LqrArgs lqr_args;
  TfArgs tf_args;
  SimArgs sim_args;
  hil::model::cli::ResponseArgs response_args;
  hil::model::cli::IdentifyArgs identify_args;
  CLI::App* lin = nullptr;
  CLI::App* c2d = nullptr;
  CLI::App* lqr = nullptr;
  CLI::App* tf = nullptr;
  CLI::App* sim = nullptr;
  CLI::App* response = nullptr;
  CLI::App* identify = nullptr;
};

CLI::App* add_linearize_command(CLI::App& app, PlantSource& lin_plant, bool& as_json) {
  auto* lin = app.add_subcommand("linearize", "A, B at an operating point (numerical Jacobian)");
  add_plant_options(lin, lin_plant);
  lin->add_flag("--json", as_json, "print JSON");
  return lin;
}

CLI::App* add_c2d_command(CLI::App& app, C2dArgs& a, bool& as_json) {
  auto* c2d = app.add_subcommand("c2d", "zero-order-hold discretisation");
  add_plant_options(c2d, a.plant);
  add_matrix_options(c2d, a.m, true, true);
  c2d->add_option("--ts", a.ts_s, "sample time, s")
      ->required()
      ->check(hil::rt::finite_positive(1e6, "seconds"));
  c2d->add_option("--output", a.output, "with --plant: the state that is the output (for tf)");
  c2d->add_flag("--json", as_json, "print JSON");
  return c2d;
}

CLI::App* add_lqr_command(CLI::App& app, LqrArgs& a, bool& as_json) {
  auto* lqr = app.add_subcommand("lqr", "discrete LQR (ZOH of A, B at --ts, then the DARE)");
  add_plant_options(lqr, a.plant);
  add_matrix_options(lqr, a.m, false, false);
  lqr->add_option("--ts", a.ts_s, "sample time, s")
      ->required()
      ->check(hil::rt::finite_positive(1e6, "seconds"));
  lqr->add_option("--q", a.q_text, "diagonal of Q, comma separated (default: ones)");
  lqr->add_option("--r", a.r_text, "diagonal of R (default 1)");
  lqr->add_flag("--discrete", a.already_discrete, "--A/--B are already Phi/Gamma");
  lqr->add_flag("--json", as_json, "print JSON");
  return lqr;
}

CLI::App* add_tf_command(CLI::App& app, TfArgs& a, bool& as_json) {
  auto* tf = app.add_subcommand("tf", "SISO transfer function, minimal after exact cancellations");
  add_plant_options(tf, a.plant);
  add_matrix_options(tf, a.m, true, true);
  tf->add_option("--ts", a.ts_s, "sample time if the matrices are discrete (z domain)")
      ->check(hil::rt::finite_range(0, 1e6, "seconds"));
  tf->add_option("--output", a.output, "with --plant: the state that is the output");
  tf->add_flag("--no-minimal", a.no_minimal, "keep cancelled pole-zero pairs");
  tf->add_flag("--json", as_json, "print JSON");
  return tf;
}

CLI::App* add_sim_command(CLI::App& app, SimArgs& a, bool& as_json) {
  auto* sim = app.add_subcommand("sim", "closed loop with the firmware controller, CSV out");
  add_plant_options(sim, a.plant);
  sim->add_option("--duration", a.sim_options.duration_s, "simulated time, s")
      ->check(hil::rt::finite_positive(1e7, "seconds"));
  sim->add_option("--step", a.sim_options.step_s, "plant step, s (default: the preset's rate)")
      ->check(hil::rt::finite_range(0, 1, "seconds"));
  sim->add_option("--control-period", a.control_period_s, "controller period, s (default: its own)")
      ->check(hil::rt::finite_range(0, 10, "seconds"));
  sim->add_option("--controller", a.controller, hil::plant::describe_controllers())
      ->check(CLI::IsMember(hil::plant::controller_choices()));
  sim->add_option("--csv", a.csv_path, "write the trajectory here");
  sim->add_option("--csv-every", a.sim_options.csv_decimation, "one row every N plant steps")
      ->check(CLI::PositiveNumber);
  sim->add_flag("--json", as_json, "print JSON");
  return sim;
}

void add_commands(CLI::App& app, CommandLine& cl) {
  app.footer(hil::rt::exit_code_table());
  app.option_defaults()->always_capture_default();
  app.require_subcommand(1);
  app.add_flag("--json", cl.as_json, "print JSON");
  cl.lin = add_linearize_command(app, cl.lin_plant, cl.as_json);
  cl.c2d = add_c2d_command(app, cl.c2d_args, cl.as_json);
  cl.lqr = add_lqr_command(app, cl.lqr_args, cl.as_json);
  cl.tf = add_tf_command(app, cl.tf_args, cl.as_json);
  cl.sim = add_sim_command(app, cl.sim_args, cl.as_json);
  cl.response = hil::model::cli::add_response_command(app, cl.response_args, cl.as_json);
  cl.identify = hil::model::cli::add_identify_command(app, cl.identify_args, cl.as_json);
}

CommandOutput run_linearize(const PlantSource& lin_plant) {
  if (lin_plant.plant.empty())
    throw std::invalid_argument("linearize needs --plant and --plant-config");
  const auto l = linearise_plant(lin_plant);
  CommandOutput o;
  o.json_out = {{"command", "linearize"},          {"plant", lin_plant.plant},
                {"states", l.state_names},         {"A", to_json(l.sys.A)},
                {"B", to_json(l.sys.B)},           {"jacobian_error_estimate", l.max_error},
                {"relative_step", l.relative_step}};
  std::ostringstream txt;
  txt << "A =\n" << text(l.sys.A) << "\nB =\n" << text(l.sys.B) << "\nstates:";
  for (const auto& n : l.state_names) txt << ' ' << n;
  txt << "\nJacobian error estimate " << l.max_error << "\n";
  o.text = txt.str();
  return o;
}

CommandOutput run_c2d(const C2dArgs& a) {
  CommandOutput o;
  const StateSpace sys = system_from(a.m, a.plant, a.output, nullptr, &o.json_out);
  const auto d = hil::model::c2d_zoh(sys.A, sys.B, a.ts_s);
  o.json_out["command"] = "c2d";
  o.json_out["ts"] = a.ts_s;
  o.json_out["Phi"] = to_json(d.Phi);
  o.json_out["Gamma"] = to_json(d.Gamma);
  o.text = "Phi =\n" + text(d.Phi) + "\nGamma =\n" + text(d.Gamma) + "\n";
  if (sys.C.rows() == 1 && sys.B.cols() == 1) {
    StateSpace ds{d.Phi, d.Gamma, sys.C, sys.D, a.ts_s};
    const auto t = hil::model::minimal(hil::model::ss_to_tf(ds));
    o.json_out["tf"] = tf_json(t);
    o.text += "G(z) =\n" + tf_text(t) + "\n";
  }
  return o;
}

// A diagonal weight matrix from "w1,w2,..." (option names it in errors); size entries exactly.
Eigen::MatrixXd diagonal_weights(const std::string& values, const char* option, Eigen::Index size) {
  const auto w = hil::model::parse_vector(values, option);
  if (w.size() != size) {
    throw std::invalid_argument(std::string(option) + " has " + std::to_string(w.size()) +
                                " entries; allowed exactly " + std::to_string(size));
  }
  return w.asDiagonal();
}

CommandOutput run_lqr(const LqrArgs& a) {
  json info;
  const StateSpace sys = system_from(a.m, a.plant, "", nullptr, &info);
  hil::model::DiscreteModel d{sys.A, sys.B};
  if (!a.already_discrete) d = hil::model::c2d_zoh(sys.A, sys.B, a.ts_s);
  const Eigen::Index n = sys.A.rows(), m = sys.B.cols();
  const Eigen::MatrixXd Q =
      a.q_text.empty() ? Eigen::MatrixXd::Identity(n, n) : diagonal_weights(a.q_text, "--q", n);
  const Eigen::MatrixXd R = diagonal_weights(a.r_text, "--r", m);
  const auto res = hil::model::dlqr(d.Phi, d.Gamma, Q, R);
  const std::vector<std::complex<double>> poles(
      res.closed_loop_poles.data(), res.closed_loop_poles.data() + res.closed_loop_poles.size());
  CommandOutput o;
  o.json_out = info;
  o.json_out["command"] = "lqr";
  o.json_out["ts"] = a.ts_s;
  o.json_out["Phi"] = to_json(d.Phi);
  o.json_out["Gamma"] = to_json(d.Gamma);
  o.json_out["Q"] = to_json(Q);
  o.json_out["R"] = to_json(R);
  o.json_out["K"] = to_json(res.K);
  o.json_out["P"] = to_json(res.P);
  o.json_out["closed_loop_poles"] = to_json(poles);
  o.json_out["riccati_residual"] = res.riccati_residual;
  o.json_out["iterations"] = res.iterations;
  std::ostringstream txt;
  txt << "Phi =\n"
      << text(d.Phi) << "\nGamma =\n"
      << text(d.Gamma) << "\nK (u = -K x) =\n"
      << text(res.K) << "\nclosed-loop poles:";
  for (const auto& p : poles) txt << ' ' << p;
  txt << "\nRiccati residual " << res.riccati_residual << "\n";
  o.text = txt.str();
  return o;
}

CommandOutput run_tf(const TfArgs& a) {
  CommandOutput o;
  StateSpace sys = system_from(a.m, a.plant, a.output, nullptr, &o.json_out);
  sys.sample_time_s = a.ts_s;
  if (sys.C.rows() == 0) {
    throw std::invalid_argument("tf needs an output: --C (or --output with --plant)");
  }
  auto t = hil::model::ss_to_tf(sys);
  if (!a.no_minimal) t = hil::model::minimal(t);
  o.json_out["command"] = "tf";
  o.json_out["tf"] = tf_json(t);
  o.text = std::string("G(") + (a.ts_s > 0 ? "z" : "s") + ") =\n" + tf_text(t) + "\n";
  return o;
}

CommandOutput run_sim(const SimArgs& a) {
  if (a.plant.plant.empty() || a.plant.preset.empty()) {
    throw std::invalid_argument("sim needs --plant and --plant-config");
  }
  auto plant = hil::plant::make_plant(a.plant.plant, a.plant.preset);
  if (!a.plant.x0.empty()) plant->reset(to_std(hil::model::parse_vector(a.plant.x0, "--x0")));
  const auto& entry = hil::plant::find_plant(a.plant.plant);
  auto controller =
      hil::plant::find_controller(entry, a.controller).make(*plant, a.control_period_s);
  std::ofstream csv;
  if (!a.csv_path.empty()) {
    csv.open(a.csv_path);
    if (!csv) throw std::invalid_argument("--csv " + a.csv_path + ": cannot open for writing");
  }
  const auto r = hil::model::run_closed_loop(*plant, *controller, a.sim_options,
                                             a.csv_path.empty() ? nullptr : &csv);
  CommandOutput o;
  o.json_out = {{"command", "sim"},
                {"plant", a.plant.plant},
                {"controller", std::string(controller->name())},
                {"control_period_s", controller->control_period_s()},
                {"steps", r.steps},
                {"simulated_s", r.simulated_s},
                {"wall_s", r.wall_s},
                {"sim_seconds_per_wall_second", r.sim_seconds_per_wall_second},
                {"max_abs_balance_angle_rad", r.max_abs_balance_angle_rad},
                {"final_balance_angle_rad", r.final_balance_angle_rad},
                {"judged_quantity", std::string(entry.judged.name)},
                {"judged_unit", std::string(entry.judged.unit)},
                {"final_state", r.final_state}};
  std::ostringstream txt;
  txt << controller->name() << " on " << a.plant.plant << ": " << r.simulated_s
      << " s simulated in " << r.wall_s << " s wall = " << r.sim_seconds_per_wall_second
      << " simulated seconds per wall second\nmax |" << entry.judged.name << "| "
      << r.max_abs_balance_angle_rad << " " << entry.judged.unit << ", final "
      << r.final_balance_angle_rad << " " << entry.judged.unit << "\n";
  o.text = txt.str();
  return o;
}

// The given subcommand (require_subcommand(1): exactly one is).
CommandOutput run_command(const CommandLine& cl) {
  if (*cl.lin) return run_linearize(cl.lin_plant);
  if (*cl.c2d) return run_c2d(cl.c2d_args);
  if (*cl.lqr) return run_lqr(cl.lqr_args);
  if (*cl.tf) return run_tf(cl.tf_args);
  if (*cl.sim) return run_sim(cl.sim_args);
  if (*cl.response) return hil::model::cli::run_response(cl.response_args);
  if (*cl.identify) return hil::model::cli::run_identify(cl.identify_args);
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hil-model: linearize, c2d, lqr, tf, sim (closed loop), response over the HIL plants"};
  CommandLine cl;
  add_commands(app, cl);
  if (const int rc = hil::rt::parse_command_line(app, argc, argv); rc >= 0) return rc;
  try {
    const CommandOutput o = run_command(cl);
    if (cl.as_json) {
      std::cout << o.json_out.dump(2) << "\n";
    } else {
      std::cout << o.text;
    }
  } catch (const std::invalid_argument& e) {  // a bad option or value
    std::cerr << "hil-model: " << e.what() << "\n";
    return hil::rt::kExitUsage;
  } catch (const std::exception& e) {  // a bad preset file, or the work itself failed
    std::cerr << "hil-model: " << e.what() << "\n";
    return hil::rt::exit_code_for(e);
  }
  return hil::rt::kExitOk;
}
