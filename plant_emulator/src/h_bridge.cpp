#include "hil/plant/h_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hil::plant {

HBridgeModel::HBridgeModel(const HBridgeParams& params)
    : params_(params), dead_time_duty_(params.dead_time_s * params.pwm_frequency_hz) {
  // Negated comparisons so that NaN is rejected too.
  if (!(params.supply_V > 0.0 && params.supply_V <= 1000.0)) {
    throw std::invalid_argument("HBridgeParams: supply_V = " + std::to_string(params.supply_V) +
                                ": out of range; allowed (0, 1000]");
  }
  if (!(params.max_duty > 0.0 && params.max_duty <= 1.0)) {
    throw std::invalid_argument("HBridgeParams: max_duty = " + std::to_string(params.max_duty) +
                                ": out of range; allowed (0, 1]");
  }
  if (!(params.dead_zone_duty >= 0.0 && params.dead_zone_duty < 1.0)) {
    throw std::invalid_argument(
        "HBridgeParams: dead_zone_duty = " + std::to_string(params.dead_zone_duty) +
        ": out of range; allowed [0, 1)");
  }
  if (!(params.pwm_frequency_hz > 0.0 && params.pwm_frequency_hz <= 1e7)) {
    throw std::invalid_argument(
        "HBridgeParams: pwm_frequency_hz = " + std::to_string(params.pwm_frequency_hz) +
        ": out of range; allowed (0, 1e7]");
  }
  if (!(params.dead_time_s >= 0.0 && params.dead_time_s <= 1e-3 &&
        params.dead_time_s * params.pwm_frequency_hz < 1.0)) {
    throw std::invalid_argument(
        "HBridgeParams: dead_time_s = " + std::to_string(params.dead_time_s) +
        ": out of range; allowed [0, 1e-3] and below one PWM period");
  }
}

double HBridgeModel::effective_duty_for(double duty) const noexcept {
  // A NaN from a broken controller must not reach the integrator: treat it as "off".
  const double saturated =
      std::isnan(duty) ? 0.0 : std::clamp(duty, -params_.max_duty, params_.max_duty);
  const double magnitude = std::abs(saturated);
  if (magnitude <= params_.dead_zone_duty) return 0.0;
  return std::copysign(std::max(0.0, magnitude - dead_time_duty_), saturated);
}

HBridgeState HBridgeModel::initial_state() const noexcept {
  HBridgeState state;
  state.supply_V_ = params_.supply_V;
  set_duty(state, 0.0);
  return state;
}

double HBridgeModel::set_duty(HBridgeState& state, double duty) const noexcept {
  state.duty_ = std::isnan(duty) ? 0.0 : std::clamp(duty, -params_.max_duty, params_.max_duty);
  state.effective_duty_ = effective_duty_for(state.duty_);
  state.open_circuit_ = open_circuit_for(state.effective_duty_);
  return state.duty_;
}

void HBridgeModel::set_supply_V(HBridgeState& state, double supply_V) const noexcept {
  if (std::isfinite(supply_V) && supply_V >= 0.0) state.supply_V_ = supply_V;
}

}  // namespace hil::plant
