#include "hil/model/response.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "hil/model/c2d.hpp"
#include "hil/model/transfer_function.hpp"

namespace hil::model {
namespace {

// More grid points than this is a typo in --duration or --dt, not a response anyone reads.
constexpr double kMaxGridPoints = 1e7;
// |y| beyond this: the response has diverged; stop before it overflows.
constexpr double kDivergedAbs = 1e150;
// A final value below this times the peak is rounding of an exact zero.
constexpr double kZeroFinal = 1e-9;
// A pole this close (relative) to the stability boundary counts as on it.
constexpr double kBoundaryTolerance = 1e-7;

std::string dims(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void require_siso(const StateSpace& s, const char* what) {
  const Eigen::Index n = s.A.rows();
  if (s.A.cols() != n || s.B.rows() != n || s.B.cols() != 1 || s.C.rows() != 1 || s.C.cols() != n ||
      s.D.rows() != 1 || s.D.cols() != 1) {
    throw std::invalid_argument(std::string(what) +
                                ": a SISO system is needed (A n x n, B n x 1, C 1 x n, D 1 x 1); "
                                "got A " +
                                dims(s.A) + ", B " + dims(s.B) + ", C " + dims(s.C) + ", D " +
                                dims(s.D));
  }
}

void require_options(const ResponseOptions& o) {
  if (!std::isfinite(o.duration_s) || !(o.duration_s > 0.0)) {
    throw std::invalid_argument("response duration " + std::to_string(o.duration_s) +
                                " s: allowed finite > 0");
  }
  if (!std::isfinite(o.dt_s) || !(o.dt_s > 0.0)) {
    throw std::invalid_argument("response grid step " + std::to_string(o.dt_s) +
                                " s: allowed finite > 0");
  }
  if (!std::isfinite(o.settle_band) || !(o.settle_band > 0.0) || o.settle_band >= 1.0) {
    throw std::invalid_argument("settling band " + std::to_string(o.settle_band) +
                                ": allowed (0, 1)");
  }
}

std::size_t grid_steps(double duration_s, double dt_s) {
  const double steps = std::round(duration_s / dt_s);
  if (steps + 1.0 > kMaxGridPoints) {
    throw std::invalid_argument("duration / grid step = " + std::to_string(steps) +
                                " grid steps; allowed at most 1e7 (a longer step or a shorter "
                                "duration)");
  }
  return static_cast<std::size_t>(std::max(1.0, steps));
}

using Complex = std::complex<double>;

// y's transfer function c (sI - A)^-1 b of the free response x' = A x, x(0) = b (or z for a
// discrete A).
struct Siso {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;

  Complex at(Complex s) const {
    const Eigen::Index n = A.rows();
    const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - A.cast<Complex>();
    return (c.cast<Complex>() * M.partialPivLu().solve(b.cast<Complex>()))(0);
  }
  // Mean of G over 8 points on the circle |s - centre| = radius (off the real axis): G(centre) to
  // (radius / distance to the nearest pole)^8 when G is analytic in the disc, by the mean value
  // property; with `times_radius`, the mean of radius |G|: about |residue| for a pole at centre.
  Complex circle_mean(Complex centre, double radius, bool times_radius) const {
    Complex sum = 0.0;
    for (int k = 0; k < 8; ++k) {
      const Complex g = at(centre + std::polar(radius, std::numbers::pi * (k + 0.5) / 4.0));
      sum += times_radius ? Complex(radius * std::abs(g)) : g;
    }
    return sum / 8.0;
  }
};

std::vector<Complex> eigenvalues(const Eigen::MatrixXd& M) {
  if (M.rows() == 0) return {};
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(M).eigenvalues();
  return {ev.data(), ev.data() + ev.size()};
}

// Eigenvalues within this (relative) of each other are one cluster: a repeated eigenvalue, or a
// Jordan block that rounding split.
constexpr double kClusterTolerance = 1e-6;

std::vector<std::vector<Complex>> clusters(const std::vector<Complex>& ev) {
  std::vector<std::vector<Complex>> out;
  for (const auto& p : ev) {
    auto it = std::find_if(out.begin(), out.end(), [&](const std::vector<Complex>& c) {
      return std::abs(c.front() - p) <= kClusterTolerance * std::max(1.0, std::abs(p));
    });
    if (it == out.end()) {
      out.push_back({p});
    } else {
      it->push_back(p);
    }
  }
  return out;
}

Complex centre(const std::vector<Complex>& c) {
  Complex sum = 0.0;
  for (const auto& p : c) sum += p;
  return sum / static_cast<double>(c.size());
}

// The poles y sees: a cluster of eigenvalues is a pole of G when radius |G| around it does not
// shrink with the radius (a residue); where G is analytic (the mode is uncontrollable or
// unobservable, its pole cancelled) it shrinks tenfold with a tenfold smaller circle. Evaluated
// away from the eigenvalues, so rounding in a hidden Jordan block does not matter.
std::vector<Complex> seen_poles(const Siso& g) {
  const auto groups = clusters(eigenvalues(g.A));
  std::vector<Complex> out;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const Complex p = centre(groups[i]);
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < groups.size(); ++j) {
      if (j != i) nearest = std::min(nearest, std::abs(centre(groups[j]) - p));
    }
    // Small: a zero further than the circle (the Tustin zero at z = -1 beside the loop's pole at
    // -1.0019) must not look like a cancellation; well above the cluster's spread.
    const double radius = std::min(1e-4 * std::max(1.0, std::abs(p)), 0.3 * nearest);
    const double wide = g.circle_mean(p, radius, true).real();
    const double narrow = g.circle_mean(p, radius / 10.0, true).real();
    if (wide > 0.0 && narrow > 0.3 * wide)
      out.insert(out.end(), groups[i].begin(), groups[i].end());
  }
  return out;
}

Stability classify(const std::vector<std::complex<double>>& poles, bool discrete) {
  Stability s = Stability::kStable;
  for (const auto& p : poles) {
    const double tol = kBoundaryTolerance * std::max(1.0, std::abs(p));
    // Distance into the unstable side: Re p for s, |z| - 1 for z.
    const double margin = discrete ? std::abs(p) - 1.0 : p.real();
    if (margin > tol) return Stability::kUnstable;
    if (margin >= -tol) s = Stability::kMarginal;
  }
  return s;
}

// lim y: 0 after an impulse; after a step D + G(0) (G(1) for z), G taken as its mean over a
// circle that holds no seen pole, so hidden eigenvalues at the point (a singular A) do not matter.
double final_value(const Siso& g, const std::vector<Complex>& poles, double direct,
                   ResponseInput input, bool discrete) {
  if (input == ResponseInput::kImpulse) return 0.0;
  if (poles.empty()) return direct;  // G has no pole: it is 0
  const Complex point = discrete ? 1.0 : 0.0;
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& p : poles) nearest = std::min(nearest, std::abs(p - point));
  return direct + g.circle_mean(point, std::min(1e-3, 0.1 * nearest), false).real();
}

// Settling time on the grid: the last time |y - y_final| exceeds the band, interpolated to the
// band's crossing before the next grid point; nullopt if still outside at the window's end.
std::optional<double> settling_time(const Response& r, double y_final, double band) {
  std::size_t last_out = r.y.size();
  for (std::size_t i = r.y.size(); i-- > 0;) {
    if (std::abs(r.y[i] - y_final) > band) {
      last_out = i;
      break;
    }
  }
  if (last_out == r.y.size()) return 0.0;
  if (last_out + 1 == r.y.size()) return std::nullopt;
  const double over = std::abs(r.y[last_out] - y_final) - band;
  const double under = std::abs(r.y[last_out + 1] - y_final) - band;
  const double fraction = over / (over - under);
  return r.time_s[last_out] + fraction * (r.time_s[last_out + 1] - r.time_s[last_out]);
}

// Peak, stability, final value and settling time of a simulated response.
void add_figures(Response& r, const Siso& g, double direct, const ResponseOptions& o) {
  const bool discrete = r.sample_time_s > 0.0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < r.y.size(); ++i) {
    if (std::abs(r.y[i]) > std::abs(r.y[at])) at = i;
  }
  r.peak = r.y[at];
  r.peak_time_s = r.time_s[at];
  r.poles = seen_poles(g);
  r.stability = r.diverged ? Stability::kUnstable : classify(r.poles, discrete);
  if (r.stability != Stability::kStable) return;
  double y_final = final_value(g, r.poles, direct, o.input, discrete);
  // A DC gain of zero (a zero at s = 0, as psi/U has) comes out at rounding level: it is zero.
  if (std::abs(y_final) <= kZeroFinal * std::abs(r.peak)) y_final = 0.0;
  r.final_value = y_final;
  r.band_reference =
      (o.input == ResponseInput::kStep && y_final != 0.0) ? std::abs(y_final) : std::abs(r.peak);
  r.settling_time_s = settling_time(r, y_final, o.settle_band * r.band_reference);
}

// Records y at grid point k; false once it has diverged.
bool record(Response& r, std::size_t k, double h, double y) {
  if (!std::isfinite(y) || std::abs(y) > kDivergedAbs) {
    r.diverged = true;
    return false;
  }
  r.time_s.push_back(static_cast<double>(k) * h);
  r.y.push_back(y);
  return true;
}

}  // namespace

const char* to_string(ResponseInput input) {
  return input == ResponseInput::kImpulse ? "impulse" : "step";
}

const char* to_string(Stability stability) {
  switch (stability) {
    case Stability::kStable:
      return "stable";
    case Stability::kMarginal:
      return "marginal";
    case Stability::kUnstable:
      return "unstable";
  }
  return "?";
}

StateSpace pid_closed_loop(const StateSpace& plant, const fw::TustinPidConfig& pid) {
  require_siso(plant, "PID loop");
  if (plant.sample_time_s != 0.0) throw std::invalid_argument("PID loop: the plant is discrete");
  if (plant.D(0, 0) != 0.0) {
    throw std::invalid_argument("PID loop: the plant must be strictly proper (D = 0)");
  }
  const Eigen::Index n = plant.A.rows();
  // The ideal derivative of e = -C x is -C (A x + B u): u appears on both sides.
  const double loop = 1.0 + pid.kd * (plant.C * plant.B)(0, 0);
  if (std::abs(loop) < 1e-12) {
    throw std::invalid_argument("PID loop: 1 + Kd C B = 0, the ideal derivative is improper");
  }
  const double g = 1.0 / loop;
  // u = g (-(Kp C + Kd C A) x + Ki z + d), z' = e = -C x.
  const Eigen::RowVectorXd state_gain = pid.kp * plant.C + pid.kd * plant.C * plant.A;
  StateSpace cl;
  cl.A = Eigen::MatrixXd::Zero(n + 1, n + 1);
  cl.A.topLeftCorner(n, n) = plant.A - g * plant.B * state_gain;
  cl.A.block(0, n, n, 1) = g * pid.ki * plant.B;
  cl.A.block(n, 0, 1, n) = -plant.C;
  cl.B = Eigen::MatrixXd::Zero(n + 1, 1);
  cl.B.topRows(n) = g * plant.B;
  cl.C = Eigen::MatrixXd::Zero(1, n + 1);
  cl.C.leftCols(n) = plant.C;
  cl.D = Eigen::MatrixXd::Zero(1, 1);
  return cl;
}

StateSpace tustin_pid_state_space(const fw::TustinPidConfig& config) {
  if (!(config.sample_time_s > 0.0) || !std::isfinite(config.sample_time_s)) {
    throw std::invalid_argument("Tustin PID: sample time " + std::to_string(config.sample_time_s) +
                                " s: allowed finite > 0");
  }
  const fw::TustinPid pid{config};
  StateSpace c = tf_to_ss({pid.b0(), pid.b1(), pid.b2()}, {1.0, 0.0, -1.0});
  c.sample_time_s = config.sample_time_s;
  return c;
}

StateSpace sampled_loop(const StateSpace& plant, const StateSpace& controller,
                        double delay_fraction) {
  require_siso(plant, "sampled loop plant");
  require_siso(controller, "sampled loop controller");
  if (plant.sample_time_s != 0.0 || !(controller.sample_time_s > 0.0) || plant.D(0, 0) != 0.0 ||
      !(delay_fraction >= 0.0 && delay_fraction <= 1.0)) {
    throw std::invalid_argument(
        "sampled loop: needs a continuous strictly proper plant, a discrete controller and a "
        "delay fraction in [0, 1]");
  }
  const double T = controller.sample_time_s;
  const auto full = c2d_zoh(plant.A, plant.B, T);
  const Eigen::Index n = plant.A.rows(), nc = controller.A.rows(), N = n + nc + 1;
  Eigen::MatrixXd gamma_new = full.Gamma, gamma_old = Eigen::MatrixXd::Zero(n, 1);
  if (delay_fraction >= 1.0) {  // a whole period late: u[k] applied over [k+1, k+2)
    gamma_new.setZero();
    gamma_old = full.Gamma;
  } else if (delay_fraction > 0.0) {
    // The old output for delay_fraction * T, then the new one for the rest of the period.
    const auto late = c2d_zoh(plant.A, plant.B, (1.0 - delay_fraction) * T);
    const auto early = c2d_zoh(plant.A, plant.B, delay_fraction * T);
    gamma_new = late.Gamma;
    gamma_old = late.Phi * early.Gamma;
  }
  // u[k] = Cc xc + Dc e[k], e[k] = -C x[k].
  Eigen::RowVectorXd u_row = Eigen::RowVectorXd::Zero(N);
  u_row.head(n) = -controller.D(0, 0) * plant.C;
  u_row.segment(n, nc) = controller.C;
  StateSpace cl;
  cl.A = Eigen::MatrixXd::Zero(N, N);
  cl.A.topLeftCorner(n, n) = full.Phi;
  cl.A.topRows(n) += gamma_new * u_row;
  cl.A.block(0, n + nc, n, 1) += gamma_old;
  cl.A.block(n, 0, nc, n) = -controller.B * plant.C;
  cl.A.block(n, n, nc, nc) = controller.A;
  cl.A.row(N - 1) = u_row;
  cl.B = Eigen::MatrixXd::Zero(N, 1);
  cl.B.topRows(n) = full.Gamma;
  cl.C = Eigen::MatrixXd::Zero(1, N);
  cl.C.leftCols(n) = plant.C;
  cl.D = Eigen::MatrixXd::Zero(1, 1);
  cl.sample_time_s = T;
  return cl;
}

std::vector<std::complex<double>> visible_poles(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                                const Eigen::RowVectorXd& c) {
  return seen_poles(Siso{A, b, c});
}

Response continuous_response(const StateSpace& sys, const ResponseOptions& o) {
  require_siso(sys, "response");
  require_options(o);
  if (sys.sample_time_s != 0.0) throw std::invalid_argument("response: the system is discrete");
  const bool impulse = o.input == ResponseInput::kImpulse;
  const double d = sys.D(0, 0);
  if (impulse && d != 0.0) {
    throw std::invalid_argument(
        "impulse response: D != 0 puts D delta(t) into y; give a strictly proper system or use "
        "the step");
  }
  const std::size_t steps = grid_steps(o.duration_s, o.dt_s);
  Response r;
  r.dt_s = o.duration_s / static_cast<double>(steps);
  const auto zoh = c2d_zoh(sys.A, sys.B, r.dt_s);
  // An impulse is the state B at 0+; a step the input 1, constant over every grid step.
  Eigen::VectorXd x = impulse ? Eigen::VectorXd(sys.B.col(0)) : Eigen::VectorXd::Zero(sys.B.rows());
  const Eigen::VectorXd drive = impulse ? Eigen::VectorXd(Eigen::VectorXd::Zero(x.size()))
                                        : Eigen::VectorXd(zoh.Gamma.col(0));
  for (std::size_t k = 0; k <= steps; ++k) {
    if (!record(r, k, r.dt_s, (sys.C * x)(0) + (impulse ? 0.0 : d))) break;
    x = zoh.Phi * x + drive;
  }
  add_figures(r, Siso{sys.A, sys.B.col(0), sys.C.row(0)}, impulse ? 0.0 : d, o);
  return r;
}

Response sampled_loop_response(const StateSpace& plant, const StateSpace& controller,
                               const ResponseOptions& o) {
  require_options(o);
  const StateSpace loop = sampled_loop(plant, controller);  // checks both systems
  const double T = controller.sample_time_s;
  const bool impulse = o.input == ResponseInput::kImpulse;
  // The grid divides the sample time, so every sample instant is a grid point.
  const auto per_sample = static_cast<std::size_t>(std::max(1.0, std::round(T / o.dt_s)));
  Response r;
  r.sample_time_s = T;
  r.dt_s = T / static_cast<double>(per_sample);
  const std::size_t steps = grid_steps(o.duration_s, r.dt_s);
  const auto zoh = c2d_zoh(plant.A, plant.B, r.dt_s);
  Eigen::VectorXd x =
      impulse ? Eigen::VectorXd(plant.B.col(0)) : Eigen::VectorXd::Zero(plant.B.rows());
  Eigen::VectorXd xc = Eigen::VectorXd::Zero(controller.A.rows());
  const double d = impulse ? 0.0 : 1.0;
  double u = 0.0;
  for (std::size_t k = 0; k <= steps; ++k) {
    const double y = (plant.C * x)(0);
    if (!record(r, k, r.dt_s, y)) break;
    if (k % per_sample == 0) {  // sample, compute, apply at once
      const double e = -y;
      u = (controller.C * xc)(0) + controller.D(0, 0) * e;
      xc = controller.A * xc + controller.B.col(0) * e;
    }
    x = zoh.Phi * x + zoh.Gamma.col(0) * (u + d);
  }
  // The sampled loop seen from the impulse's state jump, or from the step's held input.
  Eigen::VectorXd start = Eigen::VectorXd::Zero(loop.A.rows());
  start.head(plant.A.rows()) = plant.B.col(0);
  add_figures(r, Siso{loop.A, impulse ? start : Eigen::VectorXd(loop.B.col(0)), loop.C.row(0)}, 0.0,
              o);
  return r;
}

}  // namespace hil::model
