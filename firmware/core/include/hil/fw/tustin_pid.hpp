#pragma once
// PID discretised with Tustin, seed 002 eq. 71:
//   out[n] = in[n] (Kp + Ki T/2 + 2 Kd/T) + in[n-1] (Ki T - 4 Kd/T)
//          + in[n-2] (-Kp + Ki T/2 + 2 Kd/T) + out[n-2]
// (C(s) = (Kd s^2 + Kp s + Ki) / s with s = 2/T (z-1)/(z+1)). No anti-windup and no derivative
// filter, as in the paper; the output is clamped only by the caller.
// Portable: no heap, no exceptions.
namespace hil::fw {

struct TustinPidConfig {
  double kp = 109.0;  // the paper's eq. 68
  double ki = 3600.0;
  double kd = 0.471;
  double sample_time_s = 0.01;

  // The MCU build's generated configuration is checked against the registry's with it.
  bool operator==(const TustinPidConfig&) const = default;
};

class TustinPid {
 public:
  explicit TustinPid(const TustinPidConfig& config) noexcept;
  double update(double input) noexcept;
  void reset() noexcept { in1_ = in2_ = out1_ = out2_ = 0.0; }
  double b0() const noexcept { return b0_; }
  double b1() const noexcept { return b1_; }
  double b2() const noexcept { return b2_; }

 private:
  double b0_, b1_, b2_;
  double in1_ = 0, in2_ = 0, out1_ = 0, out2_ = 0;
};

}  // namespace hil::fw
