#include "hil/rig/rig_loop_wiring.hpp"

#include <stdexcept>

namespace hil::rig {

RigLoopWiring::RigLoopWiring(const RigLoopConfig& config, plant::Plant& plant, link::DutLink& link)
    : task_(std::make_unique<RigLoop>(config, plant, link, *telemetry_, *events_)) {
  task_->attach_rt_log(log_.get());
  task_->attach_timing_queue(timing_.get());
  task_->attach_link_queue(link_stats_.get());
}

rt::PeriodicLoop& RigLoopWiring::make_loop(const rt::LoopConfig& config, rt::CyclicTask& outer) {
  if (loop_) throw std::logic_error("RigLoopWiring::make_loop called twice");
  loop_ = std::make_unique<rt::PeriodicLoop>(config, outer);
  task_->attach_loop_stats(&loop_->stats());
  return *loop_;
}

void RigLoopWiring::attach(TelemetryPump& pump) noexcept {
  pump.attach_rt_log(log_.get());
  pump.attach_timing_queue(timing_.get());
  pump.attach_link_queue(link_stats_.get());
}

std::unique_ptr<TelemetryPump> RigLoopWiring::make_pump(monitor::TelemetryPublisher* publisher) {
  auto pump = std::make_unique<TelemetryPump>(*telemetry_, *events_, publisher);
  attach(*pump);
  return pump;
}

}  // namespace hil::rig
