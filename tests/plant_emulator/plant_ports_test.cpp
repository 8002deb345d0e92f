// Declared ports: every sensor port's to_physical(code the plant reads) is the plant's true
// quantity within one code, for each plant built from its default preset; actuator ports scale
// the wire duty to what the plant applies.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "hil/link/frames.hpp"
#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/cart_pendulum_config.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/registry.hpp"
#include "hil/plant/two_wheeled_robot.hpp"
#include "hil/plant/two_wheeled_robot_config.hpp"

namespace hil::plant {
namespace {

const std::filesystem::path kPresets = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";

// |port.to_physical(code) - truth| within one code (plus rounding of the double arithmetic).
void expect_within_one_code(const link::PortDescriptor& port, int32_t code, double truth) {
  EXPECT_LE(std::abs(port.to_physical(code) - truth), port.scale * (1.0 + 1e-9))
      << port.name << ": code " << code << " -> " << port.to_physical(code) << " " << port.unit
      << ", true " << truth;
}

TEST(PlantPorts, RwpEncodersGiveThetaAndTheMotorShaftAngle) {
  ReactionWheelPendulum plant(load_rwp_params(kPresets / "rwp.toml"));
  const auto ports = plant.sensor_ports();
  ASSERT_EQ(ports.size(), 2U);
  EXPECT_EQ(ports[0].name, "pendulum_angle");
  EXPECT_EQ(ports[0].kind, link::PortKind::kQuadratureCounts);
  EXPECT_DOUBLE_EQ(ports[0].scale, plant.pendulum_encoder().quantum_rad());
  const double n = plant.params().gear_ratio;
  for (const double theta : {0.0, 0.0871, -0.0871, 0.3, -1.2, 3.0}) {
    for (const double wheel : {0.0, 2.5, -40.0}) {
      plant.reset(std::array<double, 4>{theta, 0.0, wheel, 0.0});
      std::array<int32_t, 2> codes{};
      plant.read_sensors(codes);
      expect_within_one_code(ports[0], codes[0], theta);
      expect_within_one_code(ports[1], codes[1], n * (wheel - theta));
    }
  }
}

TEST(PlantPorts, RwpDutyPortIsTheBridgeDuty) {
  ReactionWheelPendulum plant(load_rwp_params(kPresets / "rwp.toml"));
  const auto a = plant.actuator_ports();
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0].kind, link::PortKind::kPwmDuty);
  for (const double d : {0.5, -0.25, 1.0}) {
    const double applied = a[0].to_physical(link::duty_to_q15(d));
    EXPECT_NEAR(applied, d, 1.0 / 32767);
    plant.set_actuators(std::array<double, 1>{applied});
    EXPECT_NEAR(plant.h_bridge().duty(), d, 1.0 / 32767);
  }
}

TEST(PlantPorts, CartPendulumAdcsGivePositionAndAngle) {
  for (const char* preset : {"cart_pendulum.toml", "cart_pendulum_dc_motor.toml"}) {
    // The mapping code <-> value; the preset's ADC noise is taken out (it is tested in
    // parts_test.cpp).
    CartPendulumParams params = load_cart_pendulum_params(kPresets / preset);
    params.position_adc.noise_std = 0.0;
    params.angle_adc.noise_std = 0.0;
    CartPendulum plant(params);
    const auto ports = plant.sensor_ports();
    ASSERT_EQ(ports.size(), 3U);
    EXPECT_EQ(ports[0].kind, link::PortKind::kAdcCode);
    EXPECT_EQ(ports[0].width_bits, 12);
    EXPECT_EQ(ports[2].kind, link::PortKind::kDigitalInputs);  // the limit switches
    EXPECT_EQ(ports[2].width_bits, 4);
    for (const double x : {0.0, 0.1234, -0.2}) {
      for (const double theta : {0.0, 0.05, -0.3}) {
        plant.reset(std::array<double, 4>{x, 0.0, theta, 0.0});
        plant.step(1e-9);  // the converters sample at the end of a step
        std::array<int32_t, 2> codes{};
        plant.read_sensors(codes);
        expect_within_one_code(ports[0], codes[0], plant.state()[CartPendulum::kX]);
        expect_within_one_code(ports[1], codes[1], plant.state()[CartPendulum::kTheta]);
      }
    }
  }
}

TEST(PlantPorts, CartPendulumServoPortIsThePositionReference) {
  CartPendulum plant(load_cart_pendulum_params(kPresets / "cart_pendulum.toml"));
  const auto a = plant.actuator_ports()[0];
  EXPECT_EQ(a.unit, "m");
  EXPECT_NEAR(a.to_physical(link::kDutyQ15Max), plant.params().servo_reference_m_per_unit, 1e-12);
  CartPendulum motor(load_cart_pendulum_params(kPresets / "cart_pendulum_dc_motor.toml"));
  EXPECT_EQ(motor.actuator_ports()[0].name, "motor_duty");
  EXPECT_NEAR(motor.actuator_ports()[0].to_physical(link::kDutyQ15Max), 1.0, 1e-12);
}

TEST(PlantPorts, RobotEncodersImuAndBatteryGiveTheirQuantities) {
  TwoWheeledRobot plant(load_two_wheeled_robot_params(kPresets / "two_wheeled_robot.toml"));
  const auto ports = plant.sensor_ports();
  ASSERT_EQ(ports.size(), TwoWheeledRobot::kSensorCount);
  for (const double psi : {0.0, 0.035, -0.2}) {
    for (const double psi_dot : {0.0, 0.7, -1.5}) {
      plant.reset(std::array<double, 4>{1.3, psi, 0.0, psi_dot});  // samples the IMU at t = 0
      std::array<int32_t, TwoWheeledRobot::kSensorCount> codes{};
      plant.read_sensors(codes);
      std::array<double, 3> force{}, rate{};
      plant.imu_truth(force, rate);
      expect_within_one_code(ports[TwoWheeledRobot::kLeftEncoder], codes[0], 1.3 + psi);
      expect_within_one_code(ports[TwoWheeledRobot::kRightEncoder], codes[1], 1.3 + psi);
      for (std::size_t axis = 0; axis < 3; ++axis) {
        expect_within_one_code(ports[TwoWheeledRobot::kAccelX + axis],
                               codes[TwoWheeledRobot::kAccelX + axis], force[axis]);
        expect_within_one_code(ports[TwoWheeledRobot::kGyroX + axis],
                               codes[TwoWheeledRobot::kGyroX + axis], rate[axis]);
      }
      expect_within_one_code(ports[TwoWheeledRobot::kBatteryAdc], codes[8],
                             plant.params().hbridge.supply_V);
    }
  }
  // Upright at rest the accelerometer's z reads +g (the "meaning" column says so).
  plant.reset(std::array<double, 4>{0.0, 0.0, 0.0, 0.0});
  std::array<int32_t, TwoWheeledRobot::kSensorCount> codes{};
  plant.read_sensors(codes);
  EXPECT_NEAR(ports[TwoWheeledRobot::kAccelZ].to_physical(codes[TwoWheeledRobot::kAccelZ]),
              plant.params().gravity_m_s2, ports[TwoWheeledRobot::kAccelZ].scale);
}

TEST(PlantPorts, NamesAreUniqueAndTablesMatchTheCounts) {
  for (const auto& entry : plant_registry()) {
    const auto plant = entry.make(kPresets / entry.default_preset);
    EXPECT_EQ(plant->sensor_ports().size(), plant->sensor_count()) << entry.name;
    EXPECT_EQ(plant->actuator_ports().size(), plant->actuator_count()) << entry.name;
    std::set<std::string_view> names;
    for (const auto& p : plant->sensor_ports()) {
      EXPECT_TRUE(names.insert(p.name).second) << entry.name << ": " << p.name;
      EXPECT_GT(p.scale, 0.0) << p.name;
      EXPECT_TRUE(p.sign == 1 || p.sign == -1) << p.name;
      EXPECT_FALSE(p.meaning.empty()) << p.name;
    }
  }
}

}  // namespace
}  // namespace hil::plant
