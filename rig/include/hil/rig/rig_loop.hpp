#pragma once
// The rig's cyclic task: each cycle it reads the DUT link, applies the newest PWM duty, steps the
// plant, and at their own rates sends sensor frames, heartbeats and telemetry. Everything here runs
// on the real-time thread: no allocation, no locks, no logging after on_start().
#include <array>
#include <atomic>
#include <cstdint>

#include "hil/link/dut_link.hpp"
#include "hil/monitor/rig_topics.hpp"
#include "hil/monitor/telemetry_sample.hpp"
#include "hil/plant/plant.hpp"
#include "hil/rig/criteria.hpp"
#include "hil/rig/fault_timeline.hpp"
#include "hil/rig/faulty_link.hpp"
#include "hil/rig/peer_uptime_tracker.hpp"
#include "hil/rig/rig_event.hpp"
#include "hil/rig/run_trace.hpp"
#include "hil/rt/clock.hpp"
#include "hil/rt/cyclic_executor.hpp"
#include "hil/rt/latency_histogram.hpp"
#include "hil/rt/periodic_loop.hpp"
#include "hil/rt/rt_log.hpp"
#include "hil/rt/spsc_queue.hpp"
#include "hil/rt/timing_summary.hpp"

namespace hil::rig {

// 32768 samples: 3.3 s at 10 kHz telemetry (32 s at 1 kHz) before the loop has to drop, for a
// publisher thread that a loaded host starves (measured here: over 1 s at load average 10; 4096
// would drop at 10 kHz then). About 7 MB, allocated and locked once.
using TelemetryQueue = rt::SpscQueue<monitor::TelemetrySample, 32768>;
using EventQueue = rt::SpscQueue<RigEvent, 256>;
using TimingQueue = rt::SpscQueue<rt::TimingSnapshot, 16>;
// 1 Hz link statistics (DUT response time and period per interval) for the hil_link topic.
using LinkQueue = rt::SpscQueue<monitor::LinkStatisticsSample, 16>;

struct RigLoopConfig {
  double plant_step_s = 1e-4;       // one RK4 step per loop period
  uint32_t sensor_divider = 10;     // a sensor frame every N plant steps (1 kHz at 10 kHz)
  uint32_t telemetry_divider = 10;  // a telemetry sample every N plant steps
  int64_t heartbeat_period_ns = 100'000'000;
  int64_t dut_timeout_ns = 50'000'000;  // no actuator frame for this long = DUT silent
  int64_t wait_for_dut_ns =
      2'000'000'000;                  // hold the plant until the DUT first answers (0 = don't)
  bool zero_duty_when_silent = true;  // a silent DUT's PWM output drops to 0 (else: hold)
  // While the plant is held and nothing at all has been heard from the DUT (no frame, no
  // heartbeat), a sensor frame at most this often: a DUT that opens its port late then finds at
  // most one queued frame of the frozen plant, not seconds of them (docs/protocol.md 9). Full rate
  // from the first thing the DUT sends.
  int64_t unheard_sensor_period_ns = 100'000'000;
  // What the run is judged on, from the plant's registry entry (PlantEntry::judged):
  // |judged(plant)| against judged_threshold, both in the quantity's unit (rad for the angle from
  // upright). nullptr: not judged (the figures stay 0 and -1).
  plant::JudgedFn judged = nullptr;
  double judged_threshold = 0.5 * 3.14159265358979323846 / 180.0;
  double settle_window_start_s = 5.0;  // max |judged| is taken from this plant time on
  // The plant's further reported quantities (PlantEntry::reported): max |value| over the run.
  static constexpr std::size_t kMaxReported = 4;
  std::array<plant::JudgedFn, kMaxReported> reported{};
  uint64_t max_plant_steps = 0;             // stop integrating after this many steps (0 = no limit)
  int64_t stats_period_ns = 1'000'000'000;  // timing snapshot export interval
  // What the rig's heartbeats declare; a DUT whose heartbeat declares another plant or port table
  // is refused (its actuator frames are ignored, kDutWrongPlant). A DUT that declares nothing
  // (plant id 0) is accepted.
  link::PlantId plant_id = link::PlantId::kUndeclared;
  uint32_t port_table_hash = 0;
};

// Results the loop accumulates; read by others only after the loop thread has been joined.
struct RigLoopResults {
  rt::LatencyHistogram dut_latency;   // sensor frame sent -> actuator frame answering it
  rt::LatencyHistogram dut_period;    // between consecutive actuator frames (rig receive times)
  uint64_t actuator_frames_lost = 0;  // gaps in the DUT's dut_seq
  uint64_t actuator_frames = 0, heartbeats_received = 0, unmatched_actuator_frames = 0;
  uint64_t refused_actuator_frames = 0;  // from a DUT that declared another plant
  // Actuator frames with fewer channels than the plant has actuators: the missing ones are 0, as
  // the protocol decodes them (docs/protocol.md 5.2).
  uint64_t short_actuator_frames = 0;
  // Actuator frames answering a sensor frame sent longer ago than dut_timeout_ns (a DUT working
  // through stale sensor frames, e.g. after it was stopped; docs/protocol.md, timing).
  uint64_t stale_answers = 0;
  // A looped-back link (or one wired to another rig): heartbeats with the rig's role and sensor
  // frames received (neither counts in heartbeats_received).
  uint64_t own_role_heartbeats = 0, sensor_frames_received = 0;
  // DUT heartbeat uptime sequences seen (PeerUptimeTracker): 1 for one DUT that never restarted.
  uint64_t dut_uptime_sequences = 0;
  // The DUT's last heartbeat declaration (0 = undeclared, or no heartbeat yet).
  uint8_t dut_plant_id = 0;
  uint32_t dut_port_table_hash = 0;
  uint64_t sensor_frames = 0, telemetry_pushed = 0;
  uint64_t plant_steps = 0;
  // The judged quantity (RigLoopConfig::judged) in its unit; "angle"/"rad" in the names because
  // all plants so far judge an angle.
  double max_abs_angle_window_rad = 0;      // over sim time >= settle_window_start_s
  double last_time_above_threshold_s = -1;  // last plant time |judged| exceeded the threshold
  double max_abs_angle_rad = 0;
  std::array<double, RigLoopConfig::kMaxReported> reported_max_abs{};  // of RigLoopConfig::reported
  bool plant_started = false;
  double plant_time_s = 0;
};

// A scenario's parts on the loop thread (all optional): the fault timeline, the link it drives
// (the FaultyLink the loop was given as its link), the criteria tracker and the trace.
struct ScenarioHooks {
  FaultTimeline* timeline = nullptr;
  FaultyLink* link = nullptr;
  CriteriaTracker* criteria = nullptr;
  RunTrace* trace = nullptr;
};

// The rig's tasks on one cyclic executor, each at its own rate:
//   plant      every period : read the link, apply the newest duty, one RK4 step, DUT watchdog
//   sensor     sensor rate  : sample the encoders, send a sensor frame
//   telemetry  telemetry rate: push a telemetry sample
//   heartbeat  10 Hz        : send a heartbeat
//   stats      1 Hz         : export a timing snapshot (wake-up latency, per-task execution)
class RigLoop final : public rt::CyclicExecutor, private link::FrameHandler {
 public:
  // clock: every time the loop takes itself (start, sensor send times, execution times); tests
  // pass a fake one. The cycle times come from the CycleInfo.
  RigLoop(const RigLoopConfig& config, plant::Plant& plant, link::DutLink& link,
          TelemetryQueue& telemetry, EventQueue& events, rt::Clock clock = {});

  void on_start() override;
  // Optional outputs (set before the loop starts).
  void attach_rt_log(rt::RtLog* log) noexcept { log_ = log; }
  void attach_timing_queue(TimingQueue* queue) noexcept { timing_ = queue; }
  void attach_link_queue(LinkQueue* queue) noexcept { link_stats_ = queue; }
  void attach_scenario(const ScenarioHooks& hooks) noexcept { scenario_ = hooks; }

  // Loop statistics are owned by the PeriodicLoop; the task reads them for telemetry.
  void attach_loop_stats(const rt::LoopStats* stats) noexcept { loop_stats_ = stats; }
  const RigLoopResults& results() const noexcept { return results_; }
  // Safe to read from any thread while the loop runs.
  bool plant_started() const noexcept { return started_flag_.load(std::memory_order_acquire); }
  bool finished() const noexcept { return finished_flag_.load(std::memory_order_acquire); }
  // Builds a telemetry sample of the current state (used for the final end-of-run sample too).
  monitor::TelemetrySample make_sample(int64_t now_ns, bool end_of_run) noexcept;

 private:
  void on_frame(const link::Frame& frame, int64_t rx_time_ns) noexcept override;
  void on_dut_heartbeat(const link::Heartbeat& hb, int64_t rx_time_ns) noexcept;
  void emit(RigEventKind kind, int64_t now_ns, int64_t value = 0) noexcept;
  // The scenario's work after a plant step (judged: the judged quantity's value now): fault
  // start/end events, criteria, trace.
  void scenario_after_step(int64_t step, int64_t now_ns, int64_t wakeup_latency_ns, double judged,
                           std::span<const double> applied) noexcept;
  // The tasks (RT-safe).
  void plant_task(const rt::CycleInfo& info) noexcept;
  void sensor_task(const rt::CycleInfo& info) noexcept;
  void telemetry_task(const rt::CycleInfo& info) noexcept;
  void heartbeat_task(const rt::CycleInfo& info) noexcept;
  void stats_task(const rt::CycleInfo& info) noexcept;

  RigLoopConfig cfg_;
  plant::Plant& plant_;
  link::DutLink& link_;
  TelemetryQueue& telemetry_;
  EventQueue& events_;
  rt::Clock clock_;
  const rt::LoopStats* loop_stats_ = nullptr;
  rt::RtLog* log_ = nullptr;
  TimingQueue* timing_ = nullptr;
  LinkQueue* link_stats_ = nullptr;
  ScenarioHooks scenario_{};
  uint64_t last_frames_bad_ = 0;  // for the link-errors criterion's first violation
  // Per stats interval (reset at every link snapshot): DUT response time and actuator period.
  rt::LatencyHistogram interval_dut_latency_, interval_dut_period_;
  uint32_t last_dut_seq_ = 0;
  bool have_dut_seq_ = false;
  int64_t last_stats_ns_ = 0;
  // Counters at the previous link snapshot.
  uint64_t prev_sensor_frames_ = 0, prev_actuator_frames_ = 0, prev_actuator_lost_ = 0,
           prev_frames_bad_ = 0;
  rt::LatencyHistogram wakeup_interval_;  // reset at every timing snapshot
  uint64_t timing_seq_ = 0;
  uint64_t last_overruns_ = 0;
  RigLoopResults results_;

  // Send times of recent sensor frames, indexed by seq, to match the DUT's answers.
  struct SentFrame {
    uint32_t seq = 0;
    int64_t sent_ns = -1;
  };
  std::array<SentFrame, 1024> sent_{};
  uint32_t sensor_seq_ = 0;
  uint32_t heartbeat_seq_ = 0;
  uint64_t telemetry_seq_ = 0;
  int64_t start_ns_ = 0;
  int64_t last_actuator_ns_ = 0;
  int64_t last_dut_latency_ns_ = -1;
  bool dut_alive_ = false;
  bool dut_heard_ = false;  // any frame or heartbeat from the DUT so far
  int64_t last_unheard_sensor_ns_ = -1;
  bool dut_refused_ = false;  // the DUT's last heartbeat declared another plant
  // Looped-back link: one kLinkLoopedBack per episode (again after this long without one).
  static constexpr int64_t kLoopedBackEpisodeNs = 1'000'000'000;
  int64_t last_own_role_ns_ = -1;
  PeerUptimeTracker peers_;  // restarted DUT, two DUTs on one link
  bool link_up_ = true;
  std::array<double, monitor::kMaxActuators> duty_{};
  // Telemetry aggregates since the previous sample.
  int64_t window_latency_max_ns_ = 0, window_exec_max_ns_ = 0, last_latency_ns_ = 0;
  int64_t cycle_woke_ns_ = 0;
  std::atomic<bool> started_flag_{false};
  std::atomic<bool> finished_flag_{false};
};

}  // namespace hil::rig
