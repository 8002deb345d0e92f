// The loop-thread calls of the plant must not allocate (real-time rule).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "allocation_counter.hpp"
#include "hil/plant/reaction_wheel_pendulum.hpp"

namespace hil::plant {
namespace {

TEST(RwpRealtime, CounterSeesAllocations) {
  // Guards the guard: if the replacement were not linked in, the test below could not fail.
  const std::size_t before = test::allocation_count();
  // An explicit call: unlike a new-expression, the compiler may not elide it.
  void* p = ::operator new(sizeof(int));
  const std::size_t after = test::allocation_count();
  ::operator delete(p);
  EXPECT_EQ(after - before, 1U);
}

TEST(RwpRealtime, LoopCallsDoNotAllocate) {
  ReactionWheelPendulum plant{RwpParams{}};
  const std::array<double, 4> x0{0.1, 0.0, 0.0, 0.0};
  plant.reset(x0);
  std::array<int32_t, 2> counts{};
  double sink = 0.0;

  const std::size_t before = test::allocation_count();
  for (int k = 0; k < 10000; ++k) {
    const std::array<double, 1> duty{(k % 200) < 100 ? 0.7 : -0.7};
    plant.set_actuators(duty);
    plant.step(1e-4);
    plant.read_sensors(counts);
    const auto x = plant.state();
    sink += x[0] + plant.time_s() + plant.theta_wrapped_rad() + plant.total_energy_J() +
            plant.angular_momentum_Nms() + plant.motor_current_A();
  }
  const std::size_t after = test::allocation_count();

  EXPECT_EQ(after - before, 0U);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_NEAR(plant.time_s(), 1.0, 1e-12);
}

}  // namespace
}  // namespace hil::plant
