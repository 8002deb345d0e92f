#pragma once
// What a reference controller looks like to its caller (hil-fw's HAL, the offline closed-loop sim):
// sensor codes in, PWM duties out, once per control period. The codes are in the plant's sensor
// port order (hil/link/ports.hpp, docs/protocol.md "Port tables").
//
// Portable: no Linux, no heap, no exceptions, no I/O. Every call is RT-safe.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace hil::fw {

class Controller {
 public:
  virtual ~Controller() = default;

  virtual std::string_view name() const noexcept = 0;
  virtual double control_period_s() const noexcept = 0;
  // Duties compute() writes (the actuator frame's channel count).
  virtual std::size_t actuator_count() const noexcept = 0;
  // Newest sensor codes of sensor frame seq (any rate; the newest wins). A frame with fewer
  // channels than the controller reads is ignored.
  virtual void on_sensor(uint32_t seq, std::span<const int32_t> codes) noexcept = 0;
  virtual bool has_sensor() const noexcept = 0;
  // seq of the sensor frame the last compute() acted on.
  virtual uint32_t sensor_seq_used() const noexcept = 0;
  // One control period: writes min(duty.size(), actuator_count()) duties in [-1, 1] and returns
  // that count.
  virtual std::size_t compute(std::span<double> duty) noexcept = 0;
  // Forgets the estimator's history and the sensor codes (as at start-up). The caller restarts
  // the controller after a stall of several control periods: the estimators difference
  // consecutive samples as if one period lay between them.
  virtual void reset() noexcept = 0;
  // The estimated tilt from upright the controller balances (rad; 0 upright), for a firmware's
  // fall trip; NaN when the controller has none (the swing-up starts hanging).
  virtual double tilt_rad() const noexcept = 0;

 protected:
  Controller() = default;
  Controller(const Controller&) = default;
  Controller& operator=(const Controller&) = default;
};

// The seed plants' reference controllers: one duty per period from the newest sensor codes,
// written to each of channels() actuators (the robot's two motors take the same duty: the paper's
// controllers balance, they do not steer). The bookkeeping the caller sees (has_sensor, the seq a
// duty acted on) is here once.
class SingleDutyController : public Controller {
 public:
  std::size_t actuator_count() const noexcept final { return channels_; }
  bool has_sensor() const noexcept final { return has_sensor_; }
  uint32_t sensor_seq_used() const noexcept final { return used_seq_; }
  std::size_t compute(std::span<double> duty) noexcept final {
    if (duty.empty()) return 0;
    used_seq_ = seq_;
    const double d = update();
    const std::size_t n = duty.size() < channels_ ? duty.size() : channels_;
    for (std::size_t i = 0; i < n; ++i) duty[i] = d;
    return n;
  }
  // One control period from the newest codes: the saturated duty (0 before the first frame).
  virtual double update() noexcept = 0;

 protected:
  explicit SingleDutyController(std::size_t channels = 1) noexcept : channels_(channels) {}
  bool has_sensor_ = false;  // set by the sensor handler, cleared by reset()
  uint32_t seq_ = 0;         // seq of the newest sensor frame

 private:
  std::size_t channels_;
  uint32_t used_seq_ = 0;
};

}  // namespace hil::fw
