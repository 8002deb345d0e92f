#pragma once
// The rig process as one object: it owns the plant, the link, DDS, the loop and its queues, the
// telemetry pump, the systemd notifier and the DUT process, and starts and stops them in one
// order. hil-rig's main() parses options, runs a RigApp and writes what it reports.
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "hil/link/make_link.hpp"
#include "hil/monitor/rig_topics_writer.hpp"
#include "hil/monitor/telemetry_publisher.hpp"
#include "hil/plant/plant.hpp"
#include "hil/plant/registry.hpp"
#include "hil/rig/cycle_counter_task.hpp"
#include "hil/rig/dut_process.hpp"
#include "hil/rig/pty_link.hpp"
#include "hil/rig/rig_loop_wiring.hpp"
#include "hil/rig/rig_options.hpp"
#include "hil/rig/scenario.hpp"
#include "hil/rig/scenario_run.hpp"
#include "hil/rig/systemd_notifier.hpp"
#include "hil/rig/telemetry_pump.hpp"
#include "hil/rt/stop_signals.hpp"
#include "hil/rt/thread_config.hpp"

namespace hil::rig {

// The plant's default preset (the registry's search: working directory, build tree, install).
std::string find_plant_config(const std::string& plant);

// How the run ended.
enum class RunEnd { kFinished, kInterrupted, kTimedOut };

// SIGINT/SIGTERM during set-up (e.g. --wait-for-monitor): nothing was started.
struct InterruptedDuringSetUp : std::runtime_error {
  InterruptedDuringSetUp() : std::runtime_error("interrupted during set-up; nothing was started") {}
};

class RigApp {
 public:
  // Set-up (nothing runs yet): the heap reserve, plant, link, DDS participant, queues and loop.
  // Throws on a bad configuration or an unavailable device, naming it, and
  // InterruptedDuringSetUp when `stop` is requested while it waits (--wait-for-monitor).
  // `scenario`: its faults and criteria (its settings are already in `options`); empty: a plain
  // run judged on the plant's default criteria.
  RigApp(RigOptions options, rt::StopSignals& stop, std::optional<Scenario> scenario = {});
  ~RigApp();
  RigApp(const RigApp&) = delete;
  RigApp& operator=(const RigApp&) = delete;

  // Starts the publisher thread, then the loop, then the DUT, then tells systemd. Returns nothing,
  // or why the run must not go on and its exit code (--require-rt and the real-time configuration
  // was not granted; under systemd, the loop did not cycle within 5 s). Everything started is
  // stopped again.
  struct StartRefusal {
    int exit_code;
    std::string message;
  };
  std::optional<StartRefusal> start();
  // Until the loop finishes the run, a stop is requested (SIGINT/SIGTERM), or the run takes far
  // longer than it should.
  RunEnd wait();
  // Stops in reverse order (loop, pump, DUT) and returns the report (JSON; docs/config.md).
  nlohmann::json stop(RunEnd end);

  // After stop(): the loop's wake-up latency histogram in cyclictest's format.
  void write_histogram(std::ostream& out) const;

 private:
  void open_telemetry();
  void configure_loop();
  void publish_status(const char* state);
  void publish_event(const char* kind, const std::string& text);
  nlohmann::json make_run_report(RunEnd end);

  RigOptions opt_;
  rt::StopSignals& stop_signals_;
  std::string plant_config_;
  std::unique_ptr<plant::Plant> plant_;
  double loop_rate_hz_ = 0;
  double initial_angle_rad_ = 0;  // the judged angle at set-up, for the report
  const plant::JudgedQuantity* judged_ = nullptr;
  link::OpenLink link_;
  std::string link_path_;
  std::string dut_path_;  // the DUT command's {tty}: link_path_, or a hang-up's symlink to it
  PtyLink pty_link_;      // removed on stop, and on a set-up that throws after it was made
  RigLoopConfig loop_config_;
  std::unique_ptr<monitor::TelemetryPublisher> publisher_;
  // Destroyed before the publisher that owns the participant.
  std::unique_ptr<monitor::RigTopicsWriter> rig_topics_;
  std::unique_ptr<ScenarioRun> scenario_run_;  // before the loop that uses its parts
  std::unique_ptr<RigLoopWiring> wiring_;
  std::unique_ptr<TelemetryPump> pump_;
  std::unique_ptr<CycleCounterTask> counted_;
  std::unique_ptr<SystemdNotifier> notifier_;
  rt::CpuDmaLatencyHold dma_latency_;
  DutProcess dut_;
  std::string dut_status_ = "not started";  // the DUT command's end, from stop()
  bool started_ = false, stopped_ = false;
};

}  // namespace hil::rig
