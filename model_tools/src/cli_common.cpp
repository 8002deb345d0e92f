// The hil-model subcommands' shared parts: system sources, options and printing.
#include "cli_common.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "hil/model/linearize.hpp"
#include "hil/model/state_space.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rt/cli_parse.hpp"

namespace hil::model::cli {

using nlohmann::json;

namespace {

std::string plant_choices_text() {
  std::string s;
  for (const auto name : hil::plant::plant_names())
    s += (s.empty() ? "" : " | ") + std::string(name);
  return s;
}

}  // namespace

json to_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

json to_json(const std::vector<std::complex<double>>& v) {
  json out = json::array();
  for (const auto& c : v) out.push_back({{"re", c.real()}, {"im", c.imag()}});
  return out;
}

std::string text(const Eigen::MatrixXd& m) {
  std::ostringstream out;
  const Eigen::IOFormat fmt(6, 0, "  ", "\n", "    [", "]");
  out << m.format(fmt);
  return out.str();
}

std::string poly_text(const std::vector<double>& c, const char* var) {
  std::ostringstream out;
  out.precision(6);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const std::size_t power = c.size() - 1 - i;
    out << (i == 0 ? "" : (c[i] < 0 ? " - " : " + ")) << (i == 0 ? c[i] : std::abs(c[i]));
    if (power >= 1) out << " " << var;
    if (power >= 2) out << "^" << power;
  }
  return out.str();
}

void add_plant_options(CLI::App* app, PlantSource& p) {
  app->add_option("--plant", p.plant, "plant name: " + plant_choices_text())
      ->check(CLI::IsMember(hil::plant::plant_choices()));
  app->add_option("--plant-config", p.preset, "TOML preset of the plant (as hil-rig's)");
  // The old spelling: still accepted, with a note (hidden from --help).
  app->add_option_function<std::string>(
         "--preset",
         [&p](const std::string& file) {
           std::fprintf(stderr, "hil-model: note: --preset is deprecated; use --plant-config\n");
           p.preset = file;
         },
         "")
      ->group("");
  app->add_option("--x0", p.x0, "operating point state, comma separated (default: zeros)");
  app->add_option("--u0", p.u0, "operating point duty (default: 0)");
  app->add_option("--states", p.states,
                  "keep only these states (indices or names, comma separated), e.g. 0,1,3");
  app->add_option("--input-scale", p.input_scale,
                  "divide B by this (e.g. the supply voltage: B per volt instead of per duty)")
      ->check(hil::rt::finite_positive());
  app->add_flag("--same-duty", p.same_duty,
                "one input for all actuators (B's columns summed): the robot's two motors "
                "driven together");
}

void add_matrix_options(CLI::App* app, MatrixSource& m, bool with_cd, bool with_tf) {
  app->add_option("--A", m.A, "A matrix: rows ';', entries ','");
  app->add_option("--B", m.B, "B matrix");
  if (with_cd) {
    app->add_option("--C", m.C, "C matrix (1 x n)");
    app->add_option("--D", m.D, "D matrix (1 x 1, default 0)");
  }
  if (with_tf) {
    app->add_option("--num", m.num, "numerator coefficients, descending powers");
    app->add_option("--den", m.den, "denominator coefficients, descending powers");
  }
}

std::vector<double> to_std(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}

Linearised linearise_plant(const PlantSource& src) {
  if (src.preset.empty()) throw std::invalid_argument("--plant needs --plant-config FILE");
  const auto plant = hil::plant::make_plant(src.plant, src.preset);
  const std::size_t n = plant->state().size();
  std::vector<double> x0(n, 0.0), u0(plant->input_count(), 0.0);
  if (!src.x0.empty()) x0 = to_std(parse_vector(src.x0, "--x0"));
  if (!src.u0.empty()) u0 = to_std(parse_vector(src.u0, "--u0"));
  auto lin = linearize(*plant, x0, u0);
  if (src.same_duty) lin.B = Eigen::MatrixXd(lin.B.rowwise().sum());
  Linearised out;
  out.plant = src.plant;
  out.max_error = lin.max_error_estimate;
  out.relative_step = lin.relative_step;
  std::vector<Eigen::Index> keep;
  const auto names = plant->state_names();
  if (src.states.empty()) {
    for (std::size_t i = 0; i < n; ++i) keep.push_back(static_cast<Eigen::Index>(i));
  } else {
    std::stringstream ss(src.states);
    std::string item;
    while (std::getline(ss, item, ',')) {
      bool found = false;
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (item == names[i] || item == std::to_string(i)) {
          keep.push_back(static_cast<Eigen::Index>(i));
          found = true;
        }
      }
      if (!found) {
        std::string allowed;
        for (std::size_t i = 0; i < names.size(); ++i) {
          allowed += (i ? ", " : "") + std::to_string(i) + "|" + std::string(names[i]);
        }
        throw std::invalid_argument("--states: \"" + item + "\" is not a state; allowed " +
                                    allowed);
      }
    }
  }
  const auto k = static_cast<Eigen::Index>(keep.size());
  out.sys.A = Eigen::MatrixXd(k, k);
  out.sys.B = Eigen::MatrixXd(k, lin.B.cols());
  for (Eigen::Index i = 0; i < k; ++i) {
    out.state_names.emplace_back(
        names[static_cast<std::size_t>(keep[static_cast<std::size_t>(i)])]);
    for (Eigen::Index j = 0; j < k; ++j) {
      out.sys.A(i, j) = lin.A(keep[static_cast<std::size_t>(i)], keep[static_cast<std::size_t>(j)]);
    }
    out.sys.B.row(i) = lin.B.row(keep[static_cast<std::size_t>(i)]) / src.input_scale;
  }
  out.sys.C = Eigen::MatrixXd::Zero(0, k);
  out.sys.D = Eigen::MatrixXd::Zero(0, lin.B.cols());
  return out;
}

// A, B (and C, D) from the command line, from num/den, or from a plant.
StateSpace system_from(const MatrixSource& m, const PlantSource& p, const std::string& output,
                       std::vector<std::string>* names, json* info) {
  if (!p.plant.empty()) {
    auto lin = linearise_plant(p);
    if (info != nullptr) {
      (*info)["plant"] = p.plant;
      (*info)["preset"] = p.preset;
      (*info)["states"] = lin.state_names;
      (*info)["jacobian_error_estimate"] = lin.max_error;
    }
    if (names != nullptr) *names = lin.state_names;
    if (!output.empty()) {
      lin.sys.C = Eigen::MatrixXd::Zero(1, lin.sys.A.rows());
      bool found = false;
      for (std::size_t i = 0; i < lin.state_names.size(); ++i) {
        if (lin.state_names[i] == output || std::to_string(i) == output) {
          lin.sys.C(0, static_cast<Eigen::Index>(i)) = 1.0;
          found = true;
        }
      }
      if (!found) throw std::invalid_argument("--output: \"" + output + "\" is not a kept state");
      lin.sys.D = Eigen::MatrixXd::Zero(1, 1);
    }
    return lin.sys;
  }
  if (!m.num.empty() || !m.den.empty()) {
    if (m.num.empty() || m.den.empty()) throw std::invalid_argument("--num and --den go together");
    return tf_to_ss(to_std(parse_vector(m.num, "--num")), to_std(parse_vector(m.den, "--den")));
  }
  if (m.A.empty() || m.B.empty()) {
    throw std::invalid_argument("give --A and --B, --num and --den, or --plant and --plant-config");
  }
  StateSpace sys;
  sys.A = parse_matrix(m.A, "--A");
  sys.B = parse_matrix(m.B, "--B");
  if (sys.A.rows() != sys.A.cols() || sys.B.rows() != sys.A.rows()) {
    throw std::invalid_argument("--A must be square and --B have as many rows (A " +
                                std::to_string(sys.A.rows()) + "x" + std::to_string(sys.A.cols()) +
                                ", B " + std::to_string(sys.B.rows()) + "x" +
                                std::to_string(sys.B.cols()) + ")");
  }
  if (!m.C.empty()) {
    sys.C = parse_matrix(m.C, "--C");
    sys.D =
        m.D.empty() ? Eigen::MatrixXd::Zero(sys.C.rows(), sys.B.cols()) : parse_matrix(m.D, "--D");
  } else {
    sys.C = Eigen::MatrixXd::Zero(0, sys.A.rows());
    sys.D = Eigen::MatrixXd::Zero(0, sys.B.cols());
  }
  return sys;
}

json tf_json(const TransferFunction& tf) {
  return {{"num", tf.num},
          {"den", tf.den},
          {"zeros", to_json(tf.zeros)},
          {"poles", to_json(tf.poles)},
          {"sample_time_s", tf.sample_time_s},
          {"cancelled_pairs", tf.cancelled_pairs}};
}

std::string tf_text(const TransferFunction& tf) {
  const char* var = tf.sample_time_s > 0.0 ? "z" : "s";
  return "  (" + poly_text(tf.num, var) + ") / (" + poly_text(tf.den, var) + ")" +
         (tf.cancelled_pairs > 0
              ? "   [" + std::to_string(tf.cancelled_pairs) + " pole-zero pair(s) cancelled]"
              : "");
}

}  // namespace hil::model::cli
