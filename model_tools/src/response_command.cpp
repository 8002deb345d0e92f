// hil-model response: options, the run, and its text / JSON / CSV.
#include "response_command.hpp"

#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "hil/model/response.hpp"
#include "hil/rt/cli_parse.hpp"

namespace hil::model::cli {

using nlohmann::json;

namespace {

constexpr double kMaxGain = 1e9;

// What the response is of: the loop, and y's name (the CSV column).
struct Setup {
  StateSpace plant;
  json info;
  std::string y_name = "y";
};

Setup setup_from(const ResponseArgs& a) {
  if (a.open_loop && a.ts_s > 0.0) {
    throw std::invalid_argument(
        "--ts: an open loop has no controller to sample; its continuous response is exact at "
        "every grid point (drop --ts or --open-loop)");
  }
  Setup s;
  s.plant = system_from(a.m, a.plant, a.output, nullptr, &s.info);
  if (s.plant.C.rows() == 0) {
    throw std::invalid_argument(
        "response needs an output: --output STATE with --plant, --C with --A/--B");
  }
  if (s.plant.B.cols() != 1) {
    throw std::invalid_argument("response needs one input; the plant has " +
                                std::to_string(s.plant.B.cols()) +
                                " (--same-duty drives all actuators with one duty)");
  }
  if (!a.plant.plant.empty()) s.y_name = a.output;
  return s;
}

fw::TustinPidConfig pid_config(const ResponseArgs& a) {
  fw::TustinPidConfig c;
  c.kp = a.kp;
  c.ki = a.ki;
  c.kd = a.kd;
  c.sample_time_s = a.ts_s;
  return c;
}

Response compute(const ResponseArgs& a, const StateSpace& plant) {
  ResponseOptions o;
  o.input = a.input == "step" ? ResponseInput::kStep : ResponseInput::kImpulse;
  o.duration_s = a.duration_s;
  o.dt_s = a.dt_s;
  o.settle_band = a.settle_band;
  if (a.open_loop) return continuous_response(plant, o);
  const auto pid = pid_config(a);
  if (a.ts_s > 0.0) return sampled_loop_response(plant, tustin_pid_state_space(pid), o);
  return continuous_response(pid_closed_loop(plant, pid), o);
}

void write_csv(const ResponseArgs& a, const std::string& y_name, const Response& r,
               std::ofstream& csv) {
  csv << "time_s," << y_name << "\n";
  char line[64];
  for (std::size_t i = 0; i < r.y.size(); ++i) {
    std::snprintf(line, sizeof line, "%.9g,%.12g\n", r.time_s[i], r.y[i]);
    csv << line;
  }
  csv.close();
  if (!csv) throw std::runtime_error("--csv " + a.csv_path + ": write failed");
}

std::string loop_text(const ResponseArgs& a) {
  if (a.open_loop) return "open loop";
  std::ostringstream out;
  out << "closed loop, PID Kp " << a.kp << " Ki " << a.ki << " Kd " << a.kd << ", "
      << (a.ts_s > 0.0 ? "sampled at T = " + std::to_string(a.ts_s) + " s (Tustin, ZOH plant)"
                       : std::string("continuous"));
  return out.str();
}

json response_json(const ResponseArgs& a, const Setup& s, const Response& r) {
  json j = s.info;
  j["command"] = "response";
  j["input"] = a.input;
  j["loop"] = a.open_loop ? "open" : "closed";
  if (!a.open_loop) {
    j["controller"] = {{"type", a.controller},
                       {"kp", a.kp},
                       {"ki", a.ki},
                       {"kd", a.kd},
                       {"sample_time_s", a.ts_s}};
  }
  j["discrete"] = r.sample_time_s > 0.0;
  j["y"] = s.y_name;
  j["duration_s"] = a.duration_s;
  j["dt_s"] = r.dt_s;
  j["samples"] = r.y.size();
  j["peak"] = r.peak;
  j["peak_abs"] = std::abs(r.peak);
  j["peak_time_s"] = r.peak_time_s;
  j["stability"] = to_string(r.stability);
  j["diverged"] = r.diverged;
  j["poles"] = to_json(r.poles);
  j["settle_band"] = a.settle_band;
  j["band_reference"] = r.final_value ? json(r.band_reference) : json(nullptr);
  j["final_value"] = r.final_value ? json(*r.final_value) : json(nullptr);
  j["settling_time_s"] = r.settling_time_s ? json(*r.settling_time_s) : json(nullptr);
  if (!a.csv_path.empty()) j["csv"] = a.csv_path;
  return j;
}

std::string response_text(const ResponseArgs& a, const Setup& s, const Response& r) {
  std::ostringstream t;
  t.precision(6);
  t << a.input << " response of " << s.y_name << ", " << loop_text(a) << "\n"
    << "  peak " << r.peak << " at " << r.peak_time_s << " s (grid " << r.dt_s << " s, "
    << r.y.size() << " points)\n";
  if (r.stability != Stability::kStable) {
    t << "  " << to_string(r.stability) << (r.diverged ? " (diverged within the window)" : "")
      << ": no final value and no settling time; the peak is the window's\n";
  } else if (!r.settling_time_s) {
    t << "  stable, final value " << *r.final_value << ", not settled within " << a.duration_s
      << " s (longer --duration)\n";
  } else {
    t << "  settles within " << a.settle_band * 100 << " % of "
      << (a.input == "step" && *r.final_value != 0.0 ? "the final value" : "the peak") << " after "
      << *r.settling_time_s << " s (final value " << *r.final_value << ")\n";
  }
  t << "  poles (" << (r.sample_time_s > 0.0 ? "z" : "s") << ", hidden modes left out):";
  for (const auto& p : r.poles) t << ' ' << p;
  t << "\n";
  return t.str();
}

}  // namespace

CLI::App* add_response_command(CLI::App& app, ResponseArgs& a, bool& as_json) {
  auto* r = app.add_subcommand(
      "response",
      "impulse / step response of y, open loop or closed with a PID (e = -y, u = PID(e) + d, the "
      "input d at the plant input), continuous or sampled; peak, time of peak, settling time "
      "(the last time |y - y_final| exceeds the band: relative to |y_final| for a step, to the "
      "peak for an impulse; none when unstable or marginal), CSV");
  add_plant_options(r, a.plant);
  add_matrix_options(r, a.m, true, true);
  r->add_option("--output", a.output, "with --plant: the state that is y");
  r->add_option("--input", a.input, "impulse (unit Dirac at t = 0) or step (unit, from t = 0)")
      ->check(CLI::IsMember({"impulse", "step"}));
  r->add_option("--controller", a.controller, "the controller closing the loop")
      ->check(CLI::IsMember({"pid"}));
  r->add_option("--kp", a.kp, "PID proportional gain")
      ->check(hil::rt::finite_range(-kMaxGain, kMaxGain));
  r->add_option("--ki", a.ki, "PID integral gain, 1/s")
      ->check(hil::rt::finite_range(-kMaxGain, kMaxGain));
  r->add_option("--kd", a.kd, "PID derivative gain, s (ideal derivative; Tustin when sampled)")
      ->check(hil::rt::finite_range(-kMaxGain, kMaxGain));
  r->add_option("--ts", a.ts_s,
                "controller sample time, s: PID by Tustin (as fw::TustinPid), ZOH plant, output "
                "applied at the sample instant; 0 = continuous loop")
      ->check(hil::rt::finite_range(0, 1e3, "seconds"));
  r->add_flag("--open-loop", a.open_loop, "the plant alone, no controller");
  r->add_option("--duration", a.duration_s, "simulated time, s")
      ->check(hil::rt::finite_positive(1e6, "seconds"));
  r->add_option("--dt", a.dt_s, "grid step, s (sampled: T / round(T / dt))")
      ->check(hil::rt::finite_positive(1.0, "seconds"));
  r->add_option("--settle-band", a.settle_band, "settling band, relative (0.02 = 2 %)")
      ->check(hil::rt::finite_range(0, 0.5, "", true));
  r->add_option("--csv", a.csv_path, "write time_s,<y> here (y named by --output, else y)");
  r->add_flag("--json", as_json, "print JSON");
  return r;
}

CommandOutput run_response(const ResponseArgs& a) {
  const Setup s = setup_from(a);
  std::ofstream csv;
  if (!a.csv_path.empty()) {  // before the work: a bad path is a usage error
    csv.open(a.csv_path);
    if (!csv) throw std::invalid_argument("--csv " + a.csv_path + ": cannot open for writing");
  }
  const Response r = compute(a, s.plant);
  if (csv.is_open()) write_csv(a, s.y_name, r, csv);
  CommandOutput o;
  o.json_out = response_json(a, s, r);
  o.text = response_text(a, s, r);
  return o;
}

}  // namespace hil::model::cli
