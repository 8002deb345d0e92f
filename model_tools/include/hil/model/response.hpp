#pragma once
// Impulse and step responses of SISO LTI systems, open loop or closed with a PID, continuous or
// sampled, simulated exactly on a grid (no Euler): the continuous system by its ZOH/matrix
// exponential transition over one grid step (exact at the grid points for an impulse, i.e. an
// initial state, and for a step, an input constant between grid points); the sampled loop with
// the plant's transition over each grid step and the controller updated at its sample instants.
//
// Figures, on the grid:
//   peak            y at the largest |y| and its time;
//   final value     the limit of y: 0 for an impulse, the DC gain for a step (stable only; below
//                   1e-9 of the peak it is taken as exactly 0);
//   settling time   the last time |y - y_final| exceeds band * reference, interpolated linearly to
//                   the band between that grid point and the next; the reference is |y_final| for
//                   a step (the peak's |y| if y_final = 0) and the peak's |y| for an impulse.
//                   Reported only for a stable response that is inside the band at the end of the
//                   window.
//   stability       from the poles y sees (visible_poles: hidden modes such as the robot's wheel
//                   angle, or an integrator cancelling a plant zero at s = 0, are left out):
//                   unstable if one is beyond the boundary (Re s > 0, |z| > 1), marginal if on it
//                   (to 1e-7 relative), else stable.
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hil/fw/tustin_pid.hpp"
#include "hil/model/state_space.hpp"

namespace hil::model {

enum class ResponseInput { kImpulse, kStep };
enum class Stability { kStable, kMarginal, kUnstable };

const char* to_string(ResponseInput input);
const char* to_string(Stability stability);

struct ResponseOptions {
  ResponseInput input = ResponseInput::kImpulse;
  double duration_s = 2.0;
  double dt_s = 1e-5;         // grid step; the sampled loop uses T / round(T / dt_s)
  double settle_band = 0.02;  // relative, see above
};

struct Response {
  std::vector<double> time_s, y;
  double dt_s = 0.0;           // the grid used
  double sample_time_s = 0.0;  // 0 = continuous loop, else the controller's T
  double peak = 0.0;           // signed y at max |y|
  double peak_time_s = 0.0;
  Stability stability = Stability::kStable;
  std::vector<std::complex<double>> poles;  // visible poles: s, or z at sample_time_s
  std::optional<double> final_value;        // stable only
  std::optional<double> settling_time_s;    // stable and settled within the window only
  double band_reference = 0.0;              // what settle_band is relative to
  bool diverged = false;                    // the simulation stopped when |y| overflowed
};

// The continuous PID loop: e = -y, u = Kp e + Ki int e + Kd de/dt (ideal derivative), plant input
// u + d. Returns the system from d to y (states: the plant's, then int e). Needs D = 0 and
// 1 + Kd C B != 0 (C B = 0 for relative degree >= 2, the usual case); throws
// std::invalid_argument otherwise.
StateSpace pid_closed_loop(const StateSpace& plant, const fw::TustinPidConfig& pid);

// fw::TustinPid as a discrete state space at pid.sample_time_s (its eq. 71 coefficients:
// C(z) = (b0 z^2 + b1 z + b2) / (z^2 - 1)).
StateSpace tustin_pid_state_space(const fw::TustinPidConfig& pid);

// The sampled loop at the controller's sample time T: plant x[k+1] = Phi x + Gamma (u + d) (ZOH),
// e[k] = -y(kT) (ideal sampling), the controller's output computed at once and applied
// delay_fraction * T later (0: at the sample instant), held until the next one. States: the
// plant's, the controller's, the output being applied. B = the input of a disturbance d held over
// each period at the plant input; C picks y. Needs the plant's D = 0.
StateSpace sampled_loop(const StateSpace& plant, const StateSpace& controller,
                        double delay_fraction = 0.0);

// Poles of y = c (xI - A)^-1 b that are not cancelled (x = s, or z for a discrete A): the
// eigenvalues of A around which |G| grows like a pole's, tested on small circles around them
// rather than by cancelling computed roots, so a hidden mode (uncontrollable from b or unobservable
// from c, e.g. a Jordan block rounding has split) is left out robustly.
std::vector<std::complex<double>> visible_poles(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                                const Eigen::RowVectorXd& c);

// Response of a continuous SISO system (sample_time_s == 0). The impulse needs D = 0 (else y has
// D delta(t)). Throws std::invalid_argument for bad options or sizes.
Response continuous_response(const StateSpace& sys, const ResponseOptions& options);

// Response of y in the sampled loop of `plant` (continuous) with `controller` (discrete, at its
// sample_time_s), the output applied at the sample instant: the impulse is a Dirac at the plant
// input at t = 0 (the state jumps by B before the first sample), the step a constant d from
// t = 0; the plant is simulated on the grid between samples, so inter-sample peaks are seen.
Response sampled_loop_response(const StateSpace& plant, const StateSpace& controller,
                               const ResponseOptions& options);

}  // namespace hil::model
