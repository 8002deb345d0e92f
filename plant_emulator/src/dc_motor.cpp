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

double DcMotor::current_A(double voltage_V, double output_speed_rad_s,
                          bool open_circuit) const noexcept {
  if (open_circuit) return 0.0;
  return (voltage_V - emf_per_output_speed_ * output_speed_rad_s) * inverse_resistance_;
}

double DcMotor::current_rate_A_s(double voltage_V, double current_A,
                                 double output_speed_rad_s) const noexcept {
  return (voltage_V - params_.resistance_ohm * current_A -
          emf_per_output_speed_ * output_speed_rad_s) *
         inverse_inductance_;
}

double DcMotor::friction_torque_Nm(double output_speed_rad_s) const noexcept {
  double friction = params_.viscous_friction_Nms * output_speed_rad_s;
  // Skipped when ideal so that the default costs no tanh.
  if (params_.coulomb_friction_Nm > 0.0) {
    friction += params_.coulomb_friction_Nm * std::tanh(output_speed_rad_s * inverse_smoothing_);
  }
  return friction;
}

double DcMotor::output_torque_Nm(double current_A, double output_speed_rad_s) const noexcept {
  return torque_per_current_ * current_A - friction_torque_Nm(output_speed_rad_s);
}

}  // namespace hil::plant
