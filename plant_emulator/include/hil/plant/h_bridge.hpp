#pragma once
// Averaged model of the 24 V H-bridge that drives the motor: the output voltage is the supply
// times the (saturated) PWM duty. Switching ripple is not modelled; at 10 kHz plant rate and a
// motor electrical time constant far below that, the averaged voltage is what the motor sees.
#include <cstdint>

namespace hil::plant {

struct HBridgeParams {
  // What the bridge does at exactly zero duty: kBrake shorts the motor terminals (V = 0, the
  // back-emf drives a braking current), kCoast opens them (i = 0).
  enum class ZeroDutyMode : std::uint8_t { kBrake, kCoast };

  double supply_V = 24.0;
  double max_duty = 1.0;  // |duty| saturates here, in (0, 1]
  ZeroDutyMode zero_mode = ZeroDutyMode::kBrake;
};

class HBridge {
 public:
  // Throws std::invalid_argument unless supply_V in (0, 1000] and max_duty in (0, 1].
  explicit HBridge(const HBridgeParams& params = HBridgeParams{});

  // RT-safe. Applies duty saturated to [-max_duty, max_duty] (NaN counts as 0) and returns the
  // duty actually applied.
  double set_duty(double duty) noexcept;

  double duty() const noexcept { return duty_; }
  double voltage_V() const noexcept { return params_.supply_V * duty_; }
  // True when the motor terminals are open (kCoast at zero duty): no current can flow.
  bool open_circuit() const noexcept {
    return params_.zero_mode == HBridgeParams::ZeroDutyMode::kCoast && duty_ == 0.0;
  }
  const HBridgeParams& params() const noexcept { return params_; }

 private:
  HBridgeParams params_;
  double duty_ = 0.0;
};

}  // namespace hil::plant
