// Model / data split of the plants: a snapshot taken mid-run replays the run bit for bit (state,
// time, sensors incl. noise, H-bridge and IMU internal state), plants sharing one model evolve
// independently, and save / restore do not allocate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "hil/plant/cart_pendulum.hpp"
#include "hil/plant/cart_pendulum_config.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"
#include "hil/plant/rwp_config.hpp"
#include "hil/plant/two_wheeled_robot.hpp"
#include "hil/plant/two_wheeled_robot_config.hpp"

namespace hil::plant {
namespace {

const std::filesystem::path kPresets = std::filesystem::path(HIL_SOURCE_DIR) / "config/plants";
// The duty changes every kHoldSteps (a 1 kHz controller on a 10 kHz plant); N is not a multiple,
// so the replay starts with a duty held from before the snapshot.
constexpr int kHoldSteps = 10;
constexpr int kLeadSteps = 2505;    // N: before the snapshot
constexpr int kReplaySteps = 3000;  // M: recorded twice
constexpr double kDt = 1e-4;

// A duty that sweeps both signs and passes zero (dead zone, coast), the same for both replays.
double duty_at(int k) {
  return 0.6 * std::sin(0.004 * k) + 0.3 * std::sin(0.031 * k);
}

struct Trace {
  std::vector<double> state;  // every step's state, concatenated
  std::vector<std::int32_t> sensors;
  std::vector<double> time_s;
};

// Steps the plant with duty_at(step) set every kHoldSteps; before_step(step) runs first.
template <class Step>
Trace run(Plant& plant, int first, int steps, Step&& before_step) {
  Trace t;
  std::vector<std::int32_t> sensors(plant.sensor_count());
  for (int k = 0; k < steps; ++k) {
    const int step = first + k;
    before_step(step);
    if (step % kHoldSteps == 0) {
      const double duty[1] = {duty_at(step)};
      plant.set_actuators(duty);
    }
    plant.step(kDt);
    plant.read_sensors(sensors);
    const auto x = plant.state();
    t.state.insert(t.state.end(), x.begin(), x.end());
    t.sensors.insert(t.sensors.end(), sensors.begin(), sensors.end());
    t.time_s.push_back(plant.time_s());
  }
  return t;
}

Trace run(Plant& plant, int first, int steps) {
  return run(plant, first, steps, [](int) {});
}

void expect_identical(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.state.size(), b.state.size());
  // operator== on the vectors: exact, element by element.
  EXPECT_TRUE(a.state == b.state) << "state differs after restore";
  EXPECT_TRUE(a.sensors == b.sensors) << "sensors differ after restore";
  EXPECT_TRUE(a.time_s == b.time_s) << "time differs after restore";
}

// The replay through the generic Plant interface, then through the plant's typed Data.
template <class P, class Data, class Step>
void check_replay(P& plant, Step&& before_step) {
  run(plant, 0, kLeadSteps, before_step);
  const std::unique_ptr<PlantSnapshot> snapshot = plant.make_snapshot();
  ASSERT_NE(snapshot, nullptr);
  ASSERT_TRUE(plant.save_snapshot(*snapshot));
  Data data = plant.make_data();
  plant.save(data);

  const Trace first = run(plant, kLeadSteps, kReplaySteps, before_step);
  ASSERT_TRUE(plant.restore_snapshot(*snapshot));
  const Trace generic = run(plant, kLeadSteps, kReplaySteps, before_step);
  expect_identical(first, generic);
  plant.restore(data);
  const Trace typed = run(plant, kLeadSteps, kReplaySteps, before_step);
  expect_identical(first, typed);
}

template <class P, class Data>
void check_replay(P& plant) {
  check_replay<P, Data>(plant, [](int) {});
}

TEST(PlantSnapshotTest, RwpReplaysBitForBit) {
  for (const char* preset : {"rwp.toml", "rwp_backlash.toml"}) {
    SCOPED_TRACE(preset);
    ReactionWheelPendulum plant{load_rwp_params(kPresets / preset)};
    check_replay<ReactionWheelPendulum, RwpData>(plant);
  }
}

CartPendulumParams noisy_cart(const char* preset) {
  CartPendulumParams p = load_cart_pendulum_params(kPresets / preset);
  // The presets are noiseless: a few codes of noise, so that the generators' state matters.
  p.position_adc.noise_std =
      3.0 * std::abs(p.position_adc.value_at_full - p.position_adc.value_at_zero) / 4096.0;
  p.angle_adc.noise_std =
      3.0 * std::abs(p.angle_adc.value_at_full - p.angle_adc.value_at_zero) / 4096.0;
  return p;
}

TEST(PlantSnapshotTest, CartPendulumReplaysBitForBitWithNoiseAndStops) {
  for (const char* preset : {"cart_pendulum.toml", "cart_pendulum_dc_motor.toml"}) {
    SCOPED_TRACE(preset);
    CartPendulum plant{noisy_cart(preset)};
    check_replay<CartPendulum, CartPendulumData>(plant);
  }
  // Full duty drives the servo cart into its stops: the holds and the impact count replay too.
  CartPendulum plant{noisy_cart("cart_pendulum.toml")};
  const double full[1] = {1.0};
  plant.set_actuators(full);
  for (int k = 0; k < 3000; ++k) plant.step(kDt);
  const auto snapshot = plant.make_snapshot();
  ASSERT_TRUE(plant.save_snapshot(*snapshot));
  const std::uint64_t impacts = plant.impact_count();
  const double reverse[1] = {-1.0};
  plant.set_actuators(reverse);
  for (int k = 0; k < 6000; ++k) plant.step(kDt);
  const std::uint64_t impacts_after = plant.impact_count();
  const Trace first = run(plant, 0, 100);
  ASSERT_TRUE(plant.restore_snapshot(*snapshot));
  EXPECT_EQ(plant.impact_count(), impacts);
  plant.set_actuators(reverse);
  for (int k = 0; k < 6000; ++k) plant.step(kDt);
  EXPECT_EQ(plant.impact_count(), impacts_after);
  expect_identical(first, run(plant, 0, 100));
}

TwoWheeledRobotParams noisy_robot(const char* preset) {
  TwoWheeledRobotParams p = load_two_wheeled_robot_params(kPresets / preset);
  // The presets are noiseless: the datasheet noise densities and a noisy battery divider.
  p.imu.accel_noise_density_g_rtHz = 400e-6;
  p.imu.gyro_noise_density_dps_rtHz = 0.005;
  p.battery_adc.noise_std = 0.03;
  return p;
}

TEST(PlantSnapshotTest, TwoWheeledRobotReplaysBitForBitWithNoiseAndBattery) {
  for (const char* preset : {"two_wheeled_robot.toml", "two_wheeled_robot_motor2.toml"}) {
    SCOPED_TRACE(preset);
    TwoWheeledRobot plant{noisy_robot(preset)};
    // A sagging battery: the bridge's supply is part of the data.
    check_replay<TwoWheeledRobot, TwoWheeledRobotData>(plant, [&plant](int k) {
      if (k % 50 == 0) plant.set_battery_V(8.4 - 1e-4 * k);
    });
  }
}

TEST(PlantSnapshotTest, PlantsSharingAModelEvolveIndependently) {
  const auto model =
      std::make_shared<const TwoWheeledRobotModel>(noisy_robot("two_wheeled_robot.toml"));
  TwoWheeledRobot a{model}, b{model};
  TwoWheeledRobot alone{noisy_robot("two_wheeled_robot.toml")};  // its own model, same params
  EXPECT_EQ(a.model().get(), b.model().get());
  std::vector<std::int32_t> sb(b.sensor_count()), salone(alone.sensor_count());
  // 50 ms: the robot is still near upright, so that its IMU registers are not saturated.
  constexpr int kSharedSteps = 500;
  // The reference runs first on its own, then a and b interleaved: state kept in common (in the
  // model or static) would make b differ from it.
  std::vector<std::int32_t> trace_b, trace_alone;
  for (int k = 0; k < kSharedSteps; ++k) {
    const double db[1] = {duty_at(k)};
    alone.set_actuators(db);
    alone.step(kDt);
    alone.read_sensors(salone);
    trace_alone.insert(trace_alone.end(), salone.begin(), salone.end());
  }
  for (int k = 0; k < kSharedSteps; ++k) {
    const double da[1] = {0.8}, db[1] = {duty_at(k)};
    a.set_actuators(da);
    a.step(kDt);
    b.set_actuators(db);
    b.step(kDt);
    b.read_sensors(sb);
    trace_b.insert(trace_b.end(), sb.begin(), sb.end());
  }
  EXPECT_TRUE(trace_b == trace_alone) << "sensors of b depend on a";
  const std::vector<double> xb(b.state().begin(), b.state().end());
  EXPECT_TRUE(xb == std::vector<double>(alone.state().begin(), alone.state().end()));
  EXPECT_NE(a.state()[TwoWheeledRobot::kTheta], b.state()[TwoWheeledRobot::kTheta]);

  // A snapshot moves between plants of one model; another model's is refused and changes nothing.
  const auto snapshot = a.make_snapshot();
  ASSERT_TRUE(a.save_snapshot(*snapshot));
  ASSERT_TRUE(b.restore_snapshot(*snapshot));
  EXPECT_TRUE(std::vector<double>(a.state().begin(), a.state().end()) ==
              std::vector<double>(b.state().begin(), b.state().end()));
  EXPECT_FALSE(alone.restore_snapshot(*snapshot));
  EXPECT_FALSE(alone.save_snapshot(*snapshot));
  EXPECT_TRUE(xb == std::vector<double>(alone.state().begin(), alone.state().end()));
  ReactionWheelPendulum rwp;
  EXPECT_FALSE(rwp.restore_snapshot(*snapshot));
}

TEST(PlantSnapshotTest, MakeDataIsTheFreshPlant) {
  CartPendulum plant{noisy_cart("cart_pendulum_dc_motor.toml")};
  CartPendulum fresh{plant.model()};
  std::vector<std::int32_t> s0(2), s1(2);
  fresh.read_sensors(s0);
  const double duty[1] = {0.5};
  plant.set_actuators(duty);
  for (int k = 0; k < 500; ++k) plant.step(kDt);
  plant.restore(plant.make_data());
  plant.read_sensors(s1);
  EXPECT_EQ(plant.time_s(), 0.0);
  EXPECT_TRUE(std::vector<double>(plant.state().begin(), plant.state().end()) ==
              std::vector<double>(fresh.state().begin(), fresh.state().end()));
  EXPECT_EQ(s0, s1);
  // The noise generators restart too: the next steps match the fresh plant's.
  expect_identical(run(plant, 0, 200), run(fresh, 0, 200));
}

TEST(PlantSnapshotTest, SaveAndRestoreDoNotAllocate) {
  ReactionWheelPendulum rwp{load_rwp_params(kPresets / "rwp_backlash.toml")};
  CartPendulum cart{noisy_cart("cart_pendulum.toml")};
  TwoWheeledRobot robot{noisy_robot("two_wheeled_robot.toml")};
  std::vector<Plant*> plants = {&rwp, &cart, &robot};
  std::vector<std::unique_ptr<PlantSnapshot>> snapshots;
  for (Plant* p : plants) snapshots.push_back(p->make_snapshot());  // setup time
  RwpData rwp_data = rwp.make_data();
  CartPendulumData cart_data = cart.make_data();
  TwoWheeledRobotData robot_data = robot.make_data();
  const double duty[1] = {0.3};

  const std::size_t before = test::allocation_count();
  int saved = 0, restored = 0;
  for (int k = 0; k < 100; ++k) {
    for (std::size_t i = 0; i < plants.size(); ++i) {
      plants[i]->set_actuators(duty);
      plants[i]->step(kDt);
      saved += plants[i]->save_snapshot(*snapshots[i]) ? 1 : 0;
      plants[i]->step(kDt);
      restored += plants[i]->restore_snapshot(*snapshots[i]) ? 1 : 0;
    }
    rwp.save(rwp_data);
    rwp.restore(rwp_data);
    cart.save(cart_data);
    cart.restore(cart_data);
    robot.save(robot_data);
    robot.restore(robot_data);
  }
  EXPECT_EQ(test::allocation_count() - before, 0u);
  EXPECT_EQ(saved, 300);
  EXPECT_EQ(restored, 300);
}

}  // namespace
}  // namespace hil::plant
