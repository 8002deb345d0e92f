#pragma once
// The port tables of the three plants, built from their parameters (encoder resolution, ADC range,
// IMU full scale). Each plant keeps its tables and returns them from sensor_ports() /
// actuator_ports(); docs/protocol.md "Port tables" lists them for the default presets.
#include <array>
#include <cstddef>

#include "hil/link/ports.hpp"
#include "hil/plant/cart_pendulum_params.hpp"
#include "hil/plant/rwp_params.hpp"
#include "hil/plant/two_wheeled_robot_params.hpp"

namespace hil::plant {

template <std::size_t Sensors, std::size_t Actuators>
struct PortTables {
  std::array<link::PortDescriptor, Sensors> sensors{};
  std::array<link::PortDescriptor, Actuators> actuators{};
};

// Throw std::invalid_argument for parameters the parts reject (the plants validate first).
PortTables<2, 1> rwp_ports(const RwpParams& p);
PortTables<3, 1> cart_pendulum_ports(const CartPendulumParams& p);
PortTables<9, 2> two_wheeled_robot_ports(const TwoWheeledRobotParams& p);

}  // namespace hil::plant
