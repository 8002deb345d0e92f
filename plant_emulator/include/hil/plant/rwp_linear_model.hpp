#pragma once
// Linearisations of the reaction-wheel pendulum at upright (docs/models.md), in the paper's
// coordinates: x = [theta_rad, theta_dot_rad_s, wheel_speed_rad_s], input u = PWM duty in [-1, 1]
// (V = supply_V * u). The wheel angle does not enter the dynamics and is dropped.
#include <Eigen/Core>

#include "hil/plant/rwp_params.hpp"

namespace hil::plant {

struct RwpLinearModel {
  Eigen::Matrix3d A;  // dx/dt = A x + B u
  Eigen::Vector3d B;
};

// Analytic Jacobian of the nonlinear model with these parameters (honours motor_speed_relative).
RwpLinearModel rwp_linear_model(const RwpParams& params) noexcept;

// Seed 000 eq. 5-8 exactly as printed. Its third column of A is 1.3046x what Tables 1-2 give.
RwpLinearModel rwp_published_linear_model() noexcept;

}  // namespace hil::plant
