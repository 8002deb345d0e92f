#include "hil/plant/dc_motor.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "config_text.hpp"

namespace hil::plant {
namespace {

void check(const char* name, double value, config_text::Range range) {
  if (!range.contains(value)) {
    throw std::invalid_argument(std::string("DcMotorParams: ") + name + " = " +
                                config_text::format_number(value) + ": out of range; allowed " +
                                range.text());
  }
}

const DcMotorParams& validated(const DcMotorParams& p) {
  using config_text::Range;
  check("resistance_ohm", p.resistance_ohm, Range::left_open(0, 1e4));
  check("inductance_H", p.inductance_H, Range::closed(0, 10));
  check("torque_constant_Nm_A", p.torque_constant_Nm_A, Range::closed(0, 10));
  check("back_emf_V_s", p.back_emf_V_s, Range::closed(0, 10));
  check("gear_ratio", p.gear_ratio, Range::left_open(0, 1000));
  check("viscous_friction_Nms", p.viscous_friction_Nms, Range::closed(0, 100));
  check("coulomb_friction_Nm", p.coulomb_friction_Nm, Range::closed(0, 100));
  check("coulomb_smoothing_rad_s", p.coulomb_smoothing_rad_s, Range::left_open(0, 10));
  return p;
}

}  // namespace

DcMotor::DcMotor(const DcMotorParams& params)
    : params_(validated(params)),
      emf_per_output_speed_(params.gear_ratio * params.back_emf_V_s),
      torque_per_current_(params.gear_ratio * params.torque_constant_Nm_A),
      inverse_resistance_(1.0 / params.resistance_ohm),
      inverse_inductance_(params.inductance_H > 0.0 ? 1.0 / params.inductance_H : 0.0),
      inverse_smoothing_(1.0 / params.coulomb_smoothing_rad_s) {}

}  // namespace hil::plant
