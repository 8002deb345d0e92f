#pragma once
// A scenario's timeline of rig-side faults, compiled at start-up into fixed storage and applied on
// the loop thread at the exact plant step (docs/scenarios.md): what the DUT's sensors read, what
// its PWM does to the plant, and what happens to the frames between them. No allocation, lock or
// system call after compile time; each apply_*() is O(events).
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

namespace hil::rig {

enum class FaultKind : uint8_t {
  // Sensor faults: what the DUT reads on one sensor channel (codes, as on the wire).
  kSensorStuck,        // the channel reads `value` (or, without one, its code at the start)
  kSensorOffset,       // code + value
  kSensorGain,         // round(code * value)
  kSensorNoise,        // code + round(N(0, value^2)), reproducible from the scenario's seed
  kSensorSpike,        // code + value in the first sensor frame at or after the start only
  kSensorDropout,      // the channel reads 0 (a sensor that went dead or reset)
  kEncoderLostCounts,  // from the start on, code - value: the counts are lost for good
  kSensorSaturation,   // code clamped to [-value, value]
  kSensorBiasDrift,    // code + round(value * (t - start)), value in counts per second
  // Actuator faults: what the plant receives of the DUT's duty on one channel (or all).
  kDutyClamp,          // duty clamped to [-value, value]
  kDutyDeadZone,       // |duty| < value -> 0
  kDutyStuck,          // duty = value (or, without one, the duty at the start)
  kDutyInverted,       // duty = -duty
  kDutyDelay,          // the duty of `cycles` plant steps ago
  kMotorDisconnected,  // duty 0 (the bridge output off: the motor brakes through its low side)
  kDutyPrbs,  // duty + value * (+1 | -1): a maximal-length PRBS (15-bit LFSR x^15 + x^14 + 1),
              // one bit held for `count` plant steps: the excitation of an identification run
  // Link faults: frames between the rig and the DUT (FaultyLink).
  kLinkDrop,       // in every block of `of` frames, the first `drop` are lost
  kLinkDelay,      // frames held for `delay_ns` (FIFO, order kept)
  kLinkCorrupt,    // every `every`-th frame to the DUT sent with one byte flipped (bad CRC)
  kLinkDuplicate,  // every frame twice
  kLinkReorder,    // consecutive frames swapped in pairs
  kLinkGarbage,    // `count` pseudo-random bytes to the DUT at the start (serial only)
  kLinkDown,       // nothing sent, everything received discarded (a cut cable)
  // Disturbances: external loads on the plant (Plant::disturbance_names, e.g. a torque on the
  // pendulum), summed over the active events on one load.
  kLoadStep,     // the load is `value` (its unit: N m or N) while active
  kLoadImpulse,  // an impulse spread over the event's duration: value = impulse / duration
  // A parameter of the plant (Plant::parameters, e.g. the supply voltage) is `value` while active
  // (the last active event in the file wins), the preset's outside.
  kParameterChange,
  kCount
};

std::string_view to_string(FaultKind kind) noexcept;
bool is_sensor_fault(FaultKind kind) noexcept;
bool is_actuator_fault(FaultKind kind) noexcept;
bool is_link_fault(FaultKind kind) noexcept;
bool is_load_event(FaultKind kind) noexcept;
bool is_plant_event(FaultKind kind) noexcept;  // a load or a parameter change

enum class LinkDirection : uint8_t { kBoth, kToDut, kFromDut };

// One compiled event. Times are plant steps from the plant's start (step k covers
// [k dt, (k+1) dt)); an event is active for start_step <= step < end_step.
struct FaultEvent {
  FaultKind kind = FaultKind::kSensorOffset;
  int64_t start_step = 0;
  int64_t end_step = std::numeric_limits<int64_t>::max();  // max: to the end of the run
  int channel = -1;  // sensor, actuator, load or parameter; -1: every actuator channel
  bool has_value = false;
  double value = 0;
  uint32_t count = 0;  // drop (of `of`), delay cycles, garbage bytes, corrupt every N, PRBS hold
  uint32_t of = 0;
  int64_t delay_ns = 0;
  LinkDirection direction = LinkDirection::kBoth;
  bool hang_up = false;  // link_down: the real link is cut too (FaultyLink's LinkCut)
};

// The PRBS of kDutyPrbs: a 15-bit Fibonacci LFSR with taps 15 and 14 (x^15 + x^14 + 1, period
// 32767). Returns the new state; its lowest bit is the output bit (1: +amplitude, 0: -amplitude).
constexpr uint16_t prbs15_next(uint16_t state) noexcept {
  const auto bit = static_cast<uint16_t>(((state >> 14) ^ (state >> 13)) & 1u);
  return static_cast<uint16_t>(((state << 1) | bit) & 0x7FFFu);
}

// A small deterministic generator (xoshiro128+-style splitmix64) for noise and garbage: the same
// seed gives the same faults on every run and every host.
class FaultRandom {
 public:
  explicit FaultRandom(uint64_t seed = 1) noexcept : state_(seed) {}
  uint64_t next() noexcept {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double gaussian() noexcept;  // Box-Muller, one value per call

 private:
  uint64_t state_;
};

class FaultTimeline {
 public:
  static constexpr std::size_t kMaxEvents = 64;
  static constexpr std::size_t kMaxChannels = 12;
  static constexpr std::size_t kMaxDelayCycles = 4096;

  // Setup time. Throws std::invalid_argument when there are more than kMaxEvents events or an
  // event is out of the storage's range (channel, delay cycles).
  FaultTimeline(std::span<const FaultEvent> events, uint64_t seed);
  FaultTimeline() = default;

  std::span<const FaultEvent> events() const noexcept { return {events_.data(), count_}; }
  // Steps at which an event starts or ends, for the rig's event log (FaultTimeline itself keeps no
  // history): true once for each event at its start step.
  bool starts_at(std::size_t i, int64_t step) const noexcept {
    return i < count_ && events_[i].start_step == step;
  }

  // RT-safe. The sensor codes as the DUT should read them at plant step `step` (plant time
  // t_s). Call once per sensor frame.
  void apply_sensors(int64_t step, double t_s, std::span<int32_t> codes) noexcept;
  // RT-safe. The duties as the plant should receive them at `step`. Call once per plant step
  // (the delay line advances with each call).
  void apply_actuators(int64_t step, std::span<double> duty) noexcept;
  // RT-safe. The plant's external loads at `step`: each the sum of its active load events, 0
  // without one. False (and nothing written) when the timeline has no load event.
  bool apply_loads(int64_t step, std::span<double> loads) const noexcept;
  // RT-safe. The plant's parameters at `step`: the value of the last active change of each, NaN
  // (the preset's) without one. False (and nothing written) when the timeline changes none.
  bool apply_parameters(int64_t step, std::span<double> values) const noexcept;

  // The active link faults at `step` (FaultyLink asks every cycle).
  struct LinkFaults {
    const FaultEvent* drop = nullptr;
    const FaultEvent* delay = nullptr;
    const FaultEvent* corrupt = nullptr;
    const FaultEvent* garbage = nullptr;  // only in the step the burst starts
    bool duplicate = false, reorder = false, down = false;
    bool hang_up = false;  // an active link_down with hang_up
    LinkDirection duplicate_dir = LinkDirection::kBoth, reorder_dir = LinkDirection::kBoth,
                  down_dir = LinkDirection::kBoth;
  };
  LinkFaults link_faults(int64_t step) const noexcept;
  FaultRandom& random() noexcept { return random_; }

 private:
  static bool active(const FaultEvent& e, int64_t step) noexcept {
    return step >= e.start_step && step < e.end_step;
  }
  int32_t apply_sensor(std::size_t i, int64_t step, double t_s, int32_t code) noexcept;

  std::array<FaultEvent, kMaxEvents> events_{};
  std::size_t count_ = 0;
  // Per event: what it captured at its start (stuck values, the spike's frame).
  std::array<double, kMaxEvents> captured_{};
  std::array<bool, kMaxEvents> captured_set_{};
  std::array<double, kMaxEvents> start_time_s_{};
  // Per kDutyPrbs event: its LFSR (never 0), advanced at the start of each held bit.
  std::array<uint16_t, kMaxEvents> prbs_{};
  // Duty history for kDutyDelay, per channel (a ring of kMaxDelayCycles steps).
  std::array<std::array<double, kMaxDelayCycles>, kMaxChannels> duty_history_{};
  uint64_t duty_history_pos_ = 0;
  bool any_delay_ = false;
  bool any_load_ = false;
  bool any_parameter_ = false;
  FaultRandom random_;
};

}  // namespace hil::rig
