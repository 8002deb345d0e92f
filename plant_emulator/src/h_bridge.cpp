#include "hil/plant/h_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hil::plant {

HBridge::HBridge(const HBridgeParams& params) : params_(params) {
  // Negated comparisons so that NaN is rejected too.
  if (!(params.supply_V > 0.0 && params.supply_V <= 1000.0)) {
    throw std::invalid_argument("HBridgeParams: supply_V = " + std::to_string(params.supply_V) +
                                ": out of range; allowed (0, 1000]");
  }
  if (!(params.max_duty > 0.0 && params.max_duty <= 1.0)) {
    throw std::invalid_argument("HBridgeParams: max_duty = " + std::to_string(params.max_duty) +
                                ": out of range; allowed (0, 1]");
  }
}

double HBridge::set_duty(double duty) noexcept {
  // A NaN from a broken controller must not reach the integrator: treat it as "off".
  duty_ = std::isnan(duty) ? 0.0 : std::clamp(duty, -params_.max_duty, params_.max_duty);
  return duty_;
}

}  // namespace hil::plant
