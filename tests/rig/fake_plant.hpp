#pragma once
// A plant with no physics, for rig loop tests: one actuator (or two), one encoder, and a state
// that only counts steps, so a test can tell from the plant alone how often and with which duty it
// ran. Optionally each step takes fake time (advances a FakeClock), so execution times are not 0.
#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string_view>

#include "fake_clock.hpp"
#include "hil/plant/plant.hpp"

namespace hil::test {

class FakePlant final : public plant::Plant {
 public:
  explicit FakePlant(std::size_t actuators = 1) : actuators_(actuators < 2 ? 1 : 2) {}
  std::string_view name() const noexcept override { return "fake"; }
  std::span<const std::string_view> state_names() const noexcept override { return names_; }
  std::size_t actuator_count() const noexcept override { return actuators_; }
  std::size_t sensor_count() const noexcept override { return 1; }
  void set_actuators(std::span<const double> duty) noexcept override {
    if (!duty.empty()) duty_ = duty[0];
    if (duty.size() > 1) duty2_ = duty[1];
  }
  // x = {steps, angle_rad}: the angle is whatever the test sets (balance judging sees it as is).
  void step(double dt_s) noexcept override {
    if (!(dt_s > 0)) return;
    x_[0] += 1;
    time_s_ += dt_s;
    last_step_duty_ = duty_;
    if (clock_ != nullptr) clock_->advance_ns(step_cost_ns_);
  }
  // The encoder reads the step count, so a sensor frame says which step it was sampled after.
  void read_sensors(std::span<int32_t> counts) const noexcept override {
    if (!counts.empty()) counts[0] = static_cast<int32_t>(x_[0]);
  }
  std::span<const double> state() const noexcept override { return x_; }
  double time_s() const noexcept override { return time_s_; }
  std::span<const link::PortDescriptor> sensor_ports() const noexcept override {
    return sensor_ports_;
  }
  std::span<const link::PortDescriptor> actuator_ports() const noexcept override {
    return std::span<const link::PortDescriptor>(actuator_ports_).first(actuators_);
  }
  // The judged quantity (RigLoopConfig::judged) a test may use.
  static double angle_rad(const plant::Plant& p) noexcept { return p.state()[1]; }
  void reset(std::span<const double> x0) override {
    if (x0.size() != x_.size()) throw std::invalid_argument("fake plant: x0 needs 2 entries");
    x_ = {x0[0], x0[1]};
    time_s_ = 0;
    duty_ = 0;
  }

  uint64_t steps() const noexcept { return static_cast<uint64_t>(x_[0]); }
  double duty() const noexcept { return duty_; }                      // as last set
  double second_duty() const noexcept { return duty2_; }              // channel 1, as last set
  double last_step_duty() const noexcept { return last_step_duty_; }  // held during the last step
  void set_angle_rad(double angle_rad) noexcept { x_[1] = angle_rad; }
  void charge_steps_to(FakeClock* clock, int64_t step_cost_ns) noexcept {
    clock_ = clock;
    step_cost_ns_ = step_cost_ns;
  }

 private:
  static constexpr std::array<std::string_view, 2> names_{"steps", "angle_rad"};
  static constexpr std::array<link::PortDescriptor, 1> sensor_ports_{
      {{"steps", link::PortKind::kQuadratureCounts, 32, "1", 1.0, 0, 1, "plant steps so far"}}};
  static constexpr std::array<link::PortDescriptor, 2> actuator_ports_{
      {{"duty", link::PortKind::kPwmDuty, 16, "1", 1.0 / 32767, 0, 1, "recorded only"},
       {"duty2", link::PortKind::kPwmDuty, 16, "1", 1.0 / 32767, 0, 1, "recorded only"}}};
  std::size_t actuators_;
  std::array<double, 2> x_{};
  double time_s_ = 0;
  double duty_ = 0, duty2_ = 0, last_step_duty_ = 0;
  FakeClock* clock_ = nullptr;
  int64_t step_cost_ns_ = 0;
};

}  // namespace hil::test
