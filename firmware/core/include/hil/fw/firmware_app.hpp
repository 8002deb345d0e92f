#pragma once
// The DUT side of protocol v2 around a Controller, for any HAL (the Cortex-M image in
// firmware/mcu; docs/protocol.md is the contract): bytes from the UART in, frames to a byte sink
// out, driven by a millisecond clock and the control timer. It decodes the rig's frames, runs the
// controller once per control period on the newest sensor frame, sends the heartbeat, and
// survives what a link does to a firmware: garbage and CRC errors (counted by the decoder), the
// rig going silent and coming back (counted; the estimator restarts), a rig restart.
//
// Portable: no heap, no exceptions, no I/O of its own. Every call is bounded.
#include <cstddef>
#include <cstdint>
#include <span>

#include "hil/fw/controller.hpp"
#include "hil/link/frame_codec.hpp"
#include "hil/link/frames.hpp"

namespace hil::fw {

// Where encoded frames go (the UART's TX ring): all of a frame or nothing.
class ByteSink {
 public:
  virtual bool write(std::span<const uint8_t> bytes) noexcept = 0;

 protected:
  ~ByteSink() = default;
};

struct FirmwareAppConfig {
  link::PlantId plant_id = link::PlantId::kUndeclared;  // sent in the heartbeat
  uint32_t port_table_hash = 0;                         // ditto (the rig refuses a mismatch)
  uint32_t heartbeat_period_ms = 100;                   // docs/protocol.md section 5.3
  // No frame at all from the rig for this long: the rig is lost (counted once per loss).
  uint32_t rig_timeout_ms = 2000;
  // No new sensor frame for this many control periods: stop answering and restart the estimator
  // (its differences would otherwise span the gap as if it were one period).
  uint32_t stale_sensor_periods = 10;
  // false: control runs on the control timer (on_control_tick); true: on every sensor frame,
  // at once (a replay of recorded frames, one answer per frame).
  bool sensor_trigger = false;
};

struct FirmwareCounters {
  uint32_t actuator_frames = 0;  // sent (or offered to a full sink: see sink_full)
  uint32_t heartbeats = 0;       // sent
  uint32_t sink_full = 0;        // frames the sink refused (TX ring full)
  uint32_t superseded = 0;       // sensor frames a newer one replaced before a control period
  uint32_t stale_sensor = 0;     // times the sensor frames stopped (estimator restarted)
  uint32_t rig_lost = 0;         // times the rig went silent for rig_timeout_ms
  uint32_t rig_back = 0;         // times frames came again after that
  uint32_t rig_restarts = 0;     // the rig's uptime went backwards
  uint32_t looped_back = 0;      // heartbeats with the DUT role (a loopback or another DUT)
};

class FirmwareApp {
 public:
  FirmwareApp(Controller& controller, const FirmwareAppConfig& config, ByteSink& sink) noexcept
      : controller_(controller), cfg_(config), sink_(sink) {}

  // Received bytes, in any split.
  void on_bytes(std::span<const uint8_t> bytes, uint32_t now_ms) noexcept;
  // One control period (the timer's interrupt, seen by the main loop): computes and sends an
  // actuator frame from the newest sensor frame, if a fresh one came.
  void on_control_tick(uint32_t now_ms) noexcept;
  // Housekeeping: the heartbeat when due, the rig-silence check.
  void poll(uint32_t now_ms) noexcept;

  const link::DecodeStats& decode_stats() const noexcept { return decoder_.stats(); }
  const FirmwareCounters& counters() const noexcept { return counters_; }
  bool rig_present() const noexcept { return rig_present_; }
  bool heard_rig() const noexcept { return ever_heard_rig_; }  // any frame since start

 private:
  void on_sensor(const link::SensorFrame& s) noexcept;
  void on_heartbeat(const link::Heartbeat& hb) noexcept;
  void send_actuator() noexcept;
  void send(const link::Frame& frame) noexcept;

  static constexpr int32_t kRigRestartToleranceMs = 250;
  Controller& controller_;
  FirmwareAppConfig cfg_;
  ByteSink& sink_;
  link::FrameDecoder decoder_;
  FirmwareCounters counters_;
  uint32_t dut_seq_ = 0;
  uint32_t hb_seq_ = 0;
  uint32_t next_heartbeat_ms_ = 0;
  uint32_t last_rig_frame_ms_ = 0;
  bool rig_present_ = false;  // a frame came within rig_timeout_ms
  bool ever_heard_rig_ = false;
  bool unused_sensor_ = false;  // a sensor frame no output used yet
  uint32_t periods_without_sensor_ = 0;
  bool have_rig_uptime_ = false;
  uint32_t rig_uptime_ms_ = 0;
};

}  // namespace hil::fw
