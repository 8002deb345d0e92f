#pragma once
// Averaged model of an H-bridge (the RWP's 24 V bridge, the robot's TB6612): the output voltage is
// the supply times the effective PWM duty. Switching ripple is not modelled; at 10 kHz plant rate
// and a motor electrical time constant far below that, the averaged voltage is what the motor sees.
//
// Effective duty (every imperfection defaults to ideal):
//   d = sat(duty, max_duty);  d = 0 if |d| <= dead_zone_duty;
//   d = sgn(d) max(0, |d| - dead_time_s * pwm_frequency_hz)   (each PWM period loses one dead time)
// The supply can change at run time (a battery: set_supply_V).
#include <cstdint>

namespace hil::plant {

struct HBridgeParams {
  // What the bridge does at exactly zero duty: kBrake shorts the motor terminals (V = 0, the
  // back-emf drives a braking current), kCoast opens them (i = 0).
  enum class ZeroDutyMode : std::uint8_t { kBrake, kCoast };

  double supply_V = 24.0;
  double max_duty = 1.0;  // |duty| saturates here, in (0, 1]
  ZeroDutyMode zero_mode = ZeroDutyMode::kBrake;
  double dead_zone_duty = 0.0;        // |duty| at or below this gives 0 V, [0, 1)
  double dead_time_s = 0.0;           // per PWM period, [0, 1e-3]
  double pwm_frequency_hz = 20000.0;  // (0, 1e7]; dead_time_s * pwm_frequency_hz must be < 1
};

class HBridge {
 public:
  // Throws std::invalid_argument unless supply_V in (0, 1000], max_duty in (0, 1] and the dead
  // zone / dead time are in range.
  explicit HBridge(const HBridgeParams& params = HBridgeParams{});

  // RT-safe. Applies duty saturated to [-max_duty, max_duty] (NaN counts as 0) and returns the
  // duty commanded after saturation; voltage_V() also applies dead zone and dead time.
  double set_duty(double duty) noexcept;
  // RT-safe. What set_duty(duty) would make effective_duty() (saturation, dead zone, dead time).
  double effective_duty_for(double duty) const noexcept;
  // RT-safe. A battery's present voltage; ignored unless finite and >= 0.
  void set_supply_V(double supply_V) noexcept;

  double duty() const noexcept { return duty_; }
  double effective_duty() const noexcept { return effective_duty_; }
  double voltage_V() const noexcept { return supply_V_ * effective_duty_; }
  double supply_V() const noexcept { return supply_V_; }
  // True when the motor terminals are open (kCoast at zero duty): no current can flow.
  bool open_circuit() const noexcept {
    return params_.zero_mode == HBridgeParams::ZeroDutyMode::kCoast && effective_duty_ == 0.0;
  }
  const HBridgeParams& params() const noexcept { return params_; }

 private:
  HBridgeParams params_;
  double duty_ = 0.0;
  double effective_duty_ = 0.0;
  double supply_V_;
  double dead_time_duty_;
};

}  // namespace hil::plant
