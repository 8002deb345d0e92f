// The plant registry: one entry per plant, found by name, each making its plant from its default
// preset, its reference controller, and the quantity the report judges.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hil/plant/registry.hpp"
#include "hil/plant/two_wheeled_robot.hpp"

namespace hil::plant {
namespace {

const std::filesystem::path kPresets = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";

TEST(PlantRegistry, HasTheThreePlantsInOrder) {
  const auto r = plant_registry();
  ASSERT_EQ(r.size(), 3U);
  EXPECT_EQ(r[0].name, "rwp");
  EXPECT_EQ(r[0].id, link::PlantId::kReactionWheelPendulum);
  EXPECT_EQ(r[1].name, "cart_pendulum");
  EXPECT_EQ(r[1].id, link::PlantId::kCartPendulum);
  EXPECT_EQ(r[2].name, "two_wheeled_robot");
  EXPECT_EQ(r[2].id, link::PlantId::kTwoWheeledRobot);
  ASSERT_EQ(plant_names().size(), r.size());
  for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(plant_names()[i], r[i].name);
}

TEST(PlantRegistry, FindPlantListsTheAllowedNames) {
  EXPECT_EQ(&find_plant("cart_pendulum"), &plant_registry()[1]);
  try {
    find_plant("cart_pole");
    FAIL() << "unknown plant accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "plant \"cart_pole\": unknown plant name; allowed \"rwp\", \"cart_pendulum\", "
              "\"two_wheeled_robot\"");
  }
}

TEST(PlantRegistry, EveryEntryMakesItsPlantAndController) {
  std::set<uint32_t> hashes;
  for (const auto& e : plant_registry()) {
    const auto plant = e.make(kPresets / e.default_preset);
    ASSERT_NE(plant, nullptr);
    EXPECT_EQ(plant->name(), e.name);
    EXPECT_EQ(&entry_of(*plant), &e);
    ASSERT_FALSE(e.controllers.empty()) << e.name;
    for (const auto& ce : e.controllers) {
      const auto c = ce.make(*plant, 0.0);
      ASSERT_NE(c, nullptr);
      EXPECT_EQ(c->actuator_count(), plant->actuator_count()) << e.name << " " << ce.name;
      EXPECT_GT(c->control_period_s(), 0.0) << e.name << " " << ce.name;
      EXPECT_DOUBLE_EQ(ce.make(*plant, 0.02)->control_period_s(), 0.02) << e.name;
      EXPECT_FALSE(c->has_sensor());
      EXPECT_EQ(&find_controller(e, ce.name), &ce);
    }
    EXPECT_EQ(&find_controller(e, ""), &e.controllers.front());
    EXPECT_TRUE(hashes.insert(port_table_hash(e, *plant)).second) << e.name;
    EXPECT_FALSE(e.judged.name.empty());
    EXPECT_EQ(e.judged.unit, "rad");
    // 0.5 deg for the pendulums, 1 deg for the robot (its encoders' quantum, registry.cpp).
    EXPECT_NEAR(e.judged.default_threshold * e.judged.report_scale,
                e.name == "two_wheeled_robot" ? 1.0 : 0.5, 1e-12)
        << e.name;
  }
}

TEST(PlantRegistry, AControllerOfAnotherPlantIsRefused) {
  const auto cart = find_plant("cart_pendulum").make(kPresets / "cart_pendulum.toml");
  EXPECT_THROW(find_plant("rwp").controllers.front().make(*cart, 0.0), std::invalid_argument);
}

TEST(PlantRegistry, AControllerNameThePlantDoesNotHaveNamesTheOnesItHas) {
  try {
    (void)find_controller(find_plant("rwp"), "paper");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "--controller paper: plant \"rwp\" has no such controller; allowed \"lqr\", "
                 "\"swing_up\"");
  }
  const auto names = controller_names();
  EXPECT_EQ(std::vector<std::string_view>(names.begin(), names.end()),
            (std::vector<std::string_view>{"lqr", "swing_up", "state_feedback", "paper"}));
}

TEST(PlantRegistry, MakePlantRejectsABadPresetNamingFileAndKey) {
  EXPECT_THROW(make_plant("rwp", kPresets / "no_such_preset.toml"), ConfigError);
  try {
    make_plant("cart_pole", kPresets / "rwp.toml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "plant");
  }
}

// Issue 13: every shipped preset given to another plant is refused naming the file, the key the
// loader stopped at, the plant it was loaded as, and the plant it belongs to.
TEST(PlantRegistry, APresetOfAnotherPlantNamesBothPlantsAndTheKey) {
  std::size_t checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kPresets)) {
    const std::string preset = entry.path().filename().string();
    const PlantEntry* owner = nullptr;
    for (const auto& e : plant_registry()) {
      if (preset.starts_with(std::string(e.name))) owner = &e;
    }
    ASSERT_NE(owner, nullptr) << preset << " is named after no plant";
    for (const auto& e : plant_registry()) {
      if (&e == owner) continue;
      try {
        (void)make_plant(e.name, entry.path());
        ADD_FAILURE() << preset << " was accepted as a preset of " << e.name;
      } catch (const ConfigError& err) {
        const std::string what = err.what();
        EXPECT_NE(what.find(entry.path().string()), std::string::npos) << what;
        EXPECT_FALSE(err.key().empty()) << what;
        EXPECT_NE(what.find("as a preset of plant \"" + std::string(e.name) + "\""),
                  std::string::npos)
            << what;
        EXPECT_NE(what.find("it is a preset of plant \"" + std::string(owner->name) +
                            "\": give --plant " + std::string(owner->name)),
                  std::string::npos)
            << what;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 2 * 9U);
}

TEST(PlantRegistry, JudgedQuantitiesAreTheAngleFromUprightAndThePitch) {
  const auto rwp = make_plant("rwp", kPresets / "rwp.toml");
  rwp->reset(std::array<double, 4>{0.2 + 2 * 3.141592653589793, 0, 0, 0});
  EXPECT_NEAR(find_plant("rwp").judged.value(*rwp), 0.2, 1e-12);  // wrapped
  const auto cart = make_plant("cart_pendulum", kPresets / "cart_pendulum.toml");
  cart->reset(std::array<double, 4>{0.1, 0, -0.3, 0});
  EXPECT_DOUBLE_EQ(find_plant("cart_pendulum").judged.value(*cart), -0.3);
  const auto robot = make_plant("two_wheeled_robot", kPresets / "two_wheeled_robot.toml");
  robot->reset(std::array<double, 4>{1.0, 0.25, 0, 0});
  EXPECT_DOUBLE_EQ(find_plant("two_wheeled_robot").judged.value(*robot), 0.25);
}

TEST(PlantRegistry, RobotControllerReadsTheImuAndBatteryPorts) {
  // The controller's port indices must name the ports its inputs are: a reordered port table
  // would silently feed it the wrong registers.
  const auto robot = make_plant("two_wheeled_robot", kPresets / "two_wheeled_robot.toml");
  const auto ports = robot->sensor_ports();
  EXPECT_EQ(ports[TwoWheeledRobot::kAccelX].name, "accel_x");
  EXPECT_EQ(ports[TwoWheeledRobot::kAccelZ].name, "accel_z");
  EXPECT_EQ(ports[TwoWheeledRobot::kGyroY].name, "gyro_y");
  EXPECT_EQ(ports[TwoWheeledRobot::kBatteryAdc].name, "battery_voltage");
  EXPECT_EQ(ports[TwoWheeledRobot::kLeftEncoder].name, "left_wheel_angle");
  EXPECT_EQ(ports[TwoWheeledRobot::kRightEncoder].name, "right_wheel_angle");
  for (const char* name : {"lqr", "paper"}) {
    auto c = make_reference_controller(*robot, 0.0, name);
    std::array<int32_t, TwoWheeledRobot::kSensorCount> codes{};
    robot->read_sensors(codes);
    c->on_sensor(7, std::span<const int32_t>(codes.data(), 4));  // truncated frame: ignored
    EXPECT_FALSE(c->has_sensor()) << name;
    c->on_sensor(8, codes);
    EXPECT_TRUE(c->has_sensor()) << name;
    std::array<double, 1> duty{};
    EXPECT_EQ(c->compute(duty), 1U);
    EXPECT_EQ(c->sensor_seq_used(), 8U);
  }
}

}  // namespace
}  // namespace hil::plant
