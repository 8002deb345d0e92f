#include "identify_command.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "hil/model/c2d.hpp"
#include "hil/rt/cli_parse.hpp"

namespace hil::model::cli {
namespace {

using nlohmann::json;

// "3" or "1:4".
OrderRange parse_range(const std::string& text, const char* option) {
  const auto colon = text.find(':');
  const auto number = [&](const std::string& s) {
    int v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc{} || end != s.data() + s.size() || v < 0 || v > 50) {
      throw std::invalid_argument(std::string(option) + " " + text +
                                  ": not an order; allowed N or FIRST:LAST with 0 <= N <= 50");
    }
    return v;
  };
  if (colon == std::string::npos) return {number(text), number(text)};
  return {number(text.substr(0, colon)), number(text.substr(colon + 1))};
}

json correlation_json(const CorrelationTest& t) {
  return {{"lags", t.lags},
          {"band", t.band},
          {"max_abs", t.max_abs},
          {"max_lag", t.max_lag},
          {"outside_band", t.outside},
          {"statistic", t.statistic},
          {"chi2_99", t.chi2_99},
          {"passed", t.passed}};
}

json fit_json(const DataFit& f) {
  return {{"samples_counted", f.counted},
          {"loss", f.loss},
          {"fit_one_step_percent", f.fit_one_step_percent},
          {"fit_simulation_percent", f.fit_simulation_percent},
          {"residual_whiteness", correlation_json(f.whiteness)},
          {"input_cross_correlation", correlation_json(f.independence)}};
}

// The continuous equivalent of B/A (ZOH), with the delays at z = 0 split off as a dead time.
json continuous_json(const TransferFunction& tf_in, double ts_s) {
  TransferFunction tf = tf_in;
  int delays = 0;
  while (tf.den.size() > tf.num.size() && tf.den.size() > 1 && tf.den.back() == 0.0) {
    tf.den.pop_back();
    ++delays;
  }
  if (tf.den.size() == 1) return {{"defined", false}, {"why", "a pure delay (no poles)"}};
  const StateSpace d = tf_to_ss(tf.num, tf.den);
  std::string why;
  const auto c = d2c_zoh(d.A, d.B, ts_s, why);
  if (!c) return {{"defined", false}, {"why", why}};
  const auto ct = minimal(ss_to_tf(StateSpace{c->A, c->B, d.C, d.D, 0.0}), 1e-6);
  json j = tf_json(ct);
  j["defined"] = true;
  j["dead_time_s"] = delays * ts_s;
  return j;
}

// Every pole of B/A strictly inside the unit circle.
bool is_stable(const PolynomialModel& m) {
  return roots_inside_unit_circle(m.A);
}

json model_json(const IdentifiedModel& r) {
  const auto& m = r.model;
  const auto tf = discrete_transfer_function(m);
  json j = {{"structure", structure_name(m.orders)},
            {"na", m.orders.na},
            {"nb", m.orders.nb},
            {"nk", m.orders.nk},
            {"A", m.A},
            {"B", m.B},
            {"A_std", standard_deviations(m, 'A')},
            {"B_std", standard_deviations(m, 'B')},
            {"parameters", m.orders.parameter_count()},
            {"stable", is_stable(m)},
            {"noise_variance", m.noise_variance},
            {"loss", r.criteria.loss},
            {"fpe", r.criteria.fpe},
            {"aic", r.criteria.aic},
            {"naic", r.criteria.naic},
            {"estimation", fit_json(r.estimation)},
            {"discrete_tf", tf_json(tf)},
            {"continuous_tf", continuous_json(tf, m.sample_time_s)}};
  if (m.orders.armax()) {
    j["nc"] = m.orders.nc;
    j["C"] = m.C;
    j["C_std"] = standard_deviations(m, 'C');
  }
  if (r.validation) j["validation"] = fit_json(*r.validation);
  if (r.armax) {
    j["convergence"] = {{"start", r.armax->start},
                        {"iterations", r.armax->iterations},
                        {"converged", r.armax->converged},
                        {"stop_reason", r.armax->stop_reason},
                        {"start_loss", r.armax->start_loss},
                        {"final_loss", r.armax->final_loss},
                        {"gradient_norm", r.armax->gradient_norm}};
  }
  return j;
}

// A model with a pole outside the unit circle (the inverted pendulum's) diverges in simulation:
// its FIT is then a huge negative number that says no more than "below -999".
std::string fit_cell(double fit_percent) {
  return fit_percent < -999.0 ? std::string("   <-999") : fmt::format("{:8.2f}", fit_percent);
}

std::string table_text(const std::vector<IdentifiedModel>& models, std::size_t aic,
                       std::size_t fpe) {
  std::string t = fmt::format("{:<12} {:>11} {:>11} {:>9} {:>8} {:>8} {:>8} {:>8} {:>6} {:>6}\n",
                              "model", "loss V", "FPE", "nAIC", "FIT1 est", "FIT1 val", "FITs est",
                              "FITs val", "white", "stable");
  for (std::size_t i = 0; i < models.size(); ++i) {
    const auto& r = models[i];
    const auto& judged = r.validation ? *r.validation : r.estimation;
    const auto val = [&](double DataFit::*f) {
      return r.validation ? fit_cell((*r.validation).*f) : std::string("       -");
    };
    t += fmt::format(
        "{:<12} {:>11.4e} {:>11.4e} {:>9.3f} {} {} {} {} {:>6} {:>6}{}\n",
        structure_name(r.model.orders), r.criteria.loss, r.criteria.fpe, r.criteria.naic,
        fit_cell(r.estimation.fit_one_step_percent), val(&DataFit::fit_one_step_percent),
        fit_cell(r.estimation.fit_simulation_percent), val(&DataFit::fit_simulation_percent),
        judged.whiteness.passed ? "yes" : "no", is_stable(r.model) ? "yes" : "no",
        std::string(i == aic ? "  <- AIC" : "") + (i == fpe ? "  <- FPE" : ""));
  }
  return t;
}

std::string poly_line(const char* name, const std::vector<double>& c,
                      const std::vector<double>& sd) {
  std::string s = fmt::format("{} =", name);
  for (std::size_t i = 0; i < c.size(); ++i) {
    s += sd[i] > 0.0 ? fmt::format(" {:.6g}(±{:.2g})", c[i], sd[i]) : fmt::format(" {:.6g}", c[i]);
  }
  return s + "\n";
}

}  // namespace

CLI::App* add_identify_command(CLI::App& app, IdentifyArgs& a, bool& as_json) {
  auto* id = app.add_subcommand(
      "identify", "ARX / ARMAX from input-output data (CSV): polynomials, loss, FPE, AIC, %FIT");
  id->add_option("--data", a.data_file, "CSV with a header line")->required();
  id->add_option("--input", a.csv.input_column, "the input's column (name or 0-based index)")
      ->required();
  id->add_option("--output", a.csv.output_column, "the output's column")->required();
  id->add_option("--time", a.csv.time_column, "the time column, s (with --ts: resampled)");
  id->add_option("--ts", a.csv.sample_time_s, "sample time, s (required without --time)")
      ->check(hil::rt::finite_range(0, 1e6, "seconds"));
  id->add_option("--model", a.model, "arx | armax")->check(CLI::IsMember({"arx", "armax"}));
  id->add_option("--na", a.na, "order of A: N or a range FIRST:LAST");
  id->add_option("--nb", a.nb, "order of B (number of b coefficients)");
  id->add_option("--nc", a.nc, "order of C (ARMAX)");
  id->add_option("--nk", a.nk, "input delay in samples");
  id->add_option("--estimation", a.estimation_samples,
                 "samples for estimation, from the first (0: the first two thirds)");
  id->add_option("--validation", a.validation_samples,
                 "samples after them for validation (0: "
                 "all the rest)");
  id->add_flag("--remove-mean", a.remove_mean, "subtract each signal's mean (of each part)");
  id->add_flag("--detrend", a.detrend, "subtract each signal's straight line (of each part)");
  id->add_option("--lags", a.request.lags, "lags of the residual tests")
      ->check(CLI::Range(1, 1000));
  id->add_option("--max-iterations", a.request.armax_options.max_iterations,
                 "ARMAX: Levenberg-Marquardt iterations at most")
      ->check(CLI::Range(1, 100000));
  id->add_flag("--json", as_json, "print JSON");
  return id;
}

CommandOutput run_identify(IdentifyArgs a) {
  a.request.armax = a.model == "armax";
  a.request.na = parse_range(a.na, "--na");
  a.request.nb = parse_range(a.nb, "--nb");
  a.request.nc = parse_range(a.nc, "--nc");
  a.request.nk = parse_range(a.nk, "--nk");
  if (a.request.armax && a.nc == "0") a.request.nc = {1, 1};
  const IoData data = read_io_csv(a.data_file, a.csv);
  const auto n = static_cast<std::size_t>(data.y.size());
  const std::size_t est = a.estimation_samples == 0 ? 2 * n / 3 : a.estimation_samples;
  IoSplit parts = split_io(data, est, a.validation_samples);
  for (IoData* p : {&parts.estimation, &parts.validation}) {
    if (a.detrend) detrend(*p);
    if (a.remove_mean) remove_means(*p);
  }
  const auto models = identify(parts.estimation, parts.validation, a.request);
  const std::size_t aic = best_by_aic(models), fpe = best_by_fpe(models);
  CommandOutput o;
  o.json_out = {{"command", "identify"},
                {"data",
                 {{"file", a.data_file},
                  {"input", data.input_name},
                  {"output", data.output_name},
                  {"sample_time_s", data.sample_time_s},
                  {"samples", n},
                  {"estimation_samples", parts.estimation.y.size()},
                  {"validation_samples", parts.validation.y.size()},
                  {"remove_mean", a.remove_mean},
                  {"detrend", a.detrend}}},
                {"models", json::array()},
                {"best_by_aic", structure_name(models[aic].model.orders)},
                {"best_by_fpe", structure_name(models[fpe].model.orders)}};
  for (const auto& m : models) o.json_out["models"].push_back(model_json(m));
  o.text = fmt::format("{} samples at {} s: {} for estimation, {} for validation\n", n,
                       data.sample_time_s, parts.estimation.y.size(), parts.validation.y.size()) +
           table_text(models, aic, fpe);
  if (models.size() == 1) {
    const auto& m = models[0].model;
    o.text += poly_line("A", m.A, standard_deviations(m, 'A')) +
              poly_line("B", m.B, standard_deviations(m, 'B'));
    if (m.orders.armax()) o.text += poly_line("C", m.C, standard_deviations(m, 'C'));
    o.text += "G(z) =\n" + tf_text(discrete_transfer_function(m)) + "\n";
    if (models[0].armax) {
      o.text += fmt::format("PEM: {} iterations, {}\n", models[0].armax->iterations,
                            models[0].armax->stop_reason);
    }
  }
  return o;
}

}  // namespace hil::model::cli
