#include "hil/fw/tustin_pid.hpp"

namespace hil::fw {

TustinPid::TustinPid(const TustinPidConfig& c) noexcept
    : b0_(c.kp + 0.5 * c.ki * c.sample_time_s + 2.0 * c.kd / c.sample_time_s),
      b1_(c.ki * c.sample_time_s - 4.0 * c.kd / c.sample_time_s),
      b2_(-c.kp + 0.5 * c.ki * c.sample_time_s + 2.0 * c.kd / c.sample_time_s) {}

double TustinPid::update(double input) noexcept {
  const double out = b0_ * input + b1_ * in1_ + b2_ * in2_ + out2_;
  in2_ = in1_;
  in1_ = input;
  out2_ = out1_;
  out1_ = out;
  return out;
}

}  // namespace hil::fw
