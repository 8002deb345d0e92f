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

// The bridge's mutable part: the commanded duty, what of it reaches the motor, the present supply.
// Plain data, so that a plant can snapshot it; only HBridgeModel changes it.
class HBridgeState {
 public:
  double duty() const noexcept { return duty_; }
  double effective_duty() const noexcept { return effective_duty_; }
  double voltage_V() const noexcept { return supply_V_ * effective_duty_; }
  double supply_V() const noexcept { return supply_V_; }
  // True when the motor terminals are open (kCoast at zero duty): no current can flow.
  bool open_circuit() const noexcept { return open_circuit_; }

 private:
  friend class HBridgeModel;
  double duty_ = 0.0;
  double effective_duty_ = 0.0;
  double supply_V_ = 0.0;
  bool open_circuit_ = false;
};

// The bridge's constants (parameters and the dead-time duty); several plants may share one.
class HBridgeModel {
 public:
  // Throws std::invalid_argument unless supply_V in (0, 1000], max_duty in (0, 1] and the dead
  // zone / dead time are in range.
  explicit HBridgeModel(const HBridgeParams& params = HBridgeParams{});

  // Zero duty at the configured supply.
  HBridgeState initial_state() const noexcept;
  // RT-safe. Applies duty saturated to [-max_duty, max_duty] (NaN counts as 0) and returns the
  // duty commanded after saturation; the effective duty also has dead zone and dead time.
  double set_duty(HBridgeState& state, double duty) const noexcept;
  // RT-safe. What set_duty(duty) would make effective_duty() (saturation, dead zone, dead time).
  double effective_duty_for(double duty) const noexcept;
  // RT-safe. Whether an effective duty leaves the terminals open (kCoast at zero).
  bool open_circuit_for(double effective_duty) const noexcept {
    return params_.zero_mode == HBridgeParams::ZeroDutyMode::kCoast && effective_duty == 0.0;
  }
  // RT-safe. A battery's present voltage; ignored unless finite and >= 0.
  void set_supply_V(HBridgeState& state, double supply_V) const noexcept;
  const HBridgeParams& params() const noexcept { return params_; }

 private:
  HBridgeParams params_;
  double dead_time_duty_;
};

// A bridge with its own state, for use outside a plant (the plants keep model and state apart).
class HBridge {
 public:
  explicit HBridge(const HBridgeParams& params = HBridgeParams{})
      : model_(params), state_(model_.initial_state()) {}

  double set_duty(double duty) noexcept { return model_.set_duty(state_, duty); }
  double effective_duty_for(double duty) const noexcept { return model_.effective_duty_for(duty); }
  void set_supply_V(double supply_V) noexcept { model_.set_supply_V(state_, supply_V); }

  double duty() const noexcept { return state_.duty(); }
  double effective_duty() const noexcept { return state_.effective_duty(); }
  double voltage_V() const noexcept { return state_.voltage_V(); }
  double supply_V() const noexcept { return state_.supply_V(); }
  bool open_circuit() const noexcept { return state_.open_circuit(); }
  const HBridgeParams& params() const noexcept { return model_.params(); }
  const HBridgeModel& model() const noexcept { return model_; }
  const HBridgeState& state() const noexcept { return state_; }

 private:
  HBridgeModel model_;
  HBridgeState state_;
};

}  // namespace hil::plant
