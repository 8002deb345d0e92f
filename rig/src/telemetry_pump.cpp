#include "hil/rig/telemetry_pump.hpp"

#include <spdlog/spdlog.h>

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cstring>

#include <fmt/format.h>

#include "hil/rt/clock.hpp"

namespace hil::rig {

TelemetryPump::TelemetryPump(TelemetryQueue& telemetry, EventQueue& events,
                             monitor::TelemetryPublisher* publisher)
    : telemetry_(telemetry), events_(events), publisher_(publisher) {}

TelemetryPump::~TelemetryPump() {
  stop();
}

std::string TelemetryPump::start() {
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
  if (fifo_priority_ <= 0) return "";
  sched_param sp{};
  sp.sched_priority = fifo_priority_;
  const int rc = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp);
  return rc == 0 ? std::string() : std::string(std::strerror(rc));
}

void TelemetryPump::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void TelemetryPump::attach_rt_log(rt::RtLog* log) {
  log_drain_ = log != nullptr ? std::make_unique<rt::RtLogDrain>(*log) : nullptr;
}

void TelemetryPump::drain() {
  if (log_drain_) log_drain_->drain();
  if (timing_ != nullptr) {
    rt::TimingSnapshot t;
    while (timing_->try_pop(t)) {
      last_timing_ = t;
      timing_snapshots_.fetch_add(1);
      if (rig_topics_ != nullptr) {
        monitor::TimingStatisticsSample m;
        m.rig_time_ns = t.time_ns;
        m.interval_ns = have_timing_ ? t.time_ns - prev_timing_ns_ : 0;
        m.cycles_total = t.cycles;
        m.overruns_total = t.overruns;
        m.overruns_interval = t.overruns - (have_timing_ ? prev_overruns_ : 0);
        m.skipped_periods_total = t.skipped_periods;
        m.wakeup_p50_ns = t.wakeup_interval.p50_ns;
        m.wakeup_p99_ns = t.wakeup_interval.p99_ns;
        m.wakeup_max_ns = t.wakeup_interval.max_ns;
        m.wakeup_max_total_ns = t.wakeup_total.max_ns;
        m.telemetry_drained = drained_.load(std::memory_order_relaxed);
        m.telemetry_queue_drops = telemetry_.drops();
        if (publisher_ != nullptr) {
          m.telemetry_published = publisher_->published();
          m.telemetry_publish_errors = publisher_->errors();
        }
        m.snapshot_queue_drops = timing_->drops() + (link_ != nullptr ? link_->drops() : 0);
        rig_topics_->publish(m);
        have_timing_ = true;
        prev_timing_ns_ = t.time_ns;
        prev_overruns_ = t.overruns;
      }
      spdlog::debug("timing: wake-up p99 {} us max {} us over the last second, overruns {}",
                    static_cast<double>(t.wakeup_interval.p99_ns) / 1e3,
                    static_cast<double>(t.wakeup_interval.max_ns) / 1e3, t.overruns);
    }
  }
  if (link_ != nullptr) {
    monitor::LinkStatisticsSample l;
    while (link_->try_pop(l)) {
      if (rig_topics_ != nullptr) rig_topics_->publish(l);
    }
  }
  monitor::TelemetrySample sample;
  while (telemetry_.try_pop(sample)) {
    if (publisher_ != nullptr) publisher_->publish(sample);
    drained_.fetch_add(1, std::memory_order_relaxed);
  }
  RigEvent ev;
  while (events_.try_pop(ev)) {
    events_log_.add(ev);
    if (rig_topics_ != nullptr) {
      monitor::EventSample e;
      e.time_ns = ev.time_ns;
      e.sim_time_s = ev.sim_time_s;
      monitor::set_fixed(e.kind, to_string(ev.kind));
      e.value = static_cast<double>(ev.value) / 1e6;
      monitor::set_fixed(e.text, describe(ev));
      rig_topics_->publish(e);
    }
    const auto level = ev.kind == RigEventKind::kDutSilent || ev.kind == RigEventKind::kLinkDown ||
                               ev.kind == RigEventKind::kDutWaitTimedOut ||
                               ev.kind == RigEventKind::kDutWrongPlant ||
                               ev.kind == RigEventKind::kLinkLoopedBack ||
                               ev.kind == RigEventKind::kDutRestarted ||
                               ev.kind == RigEventKind::kDutSecondPeer
                           ? spdlog::level::warn
                           : spdlog::level::info;
    spdlog::log(level, "event {}", describe(ev));
  }
}

// Another rig process publishing status under this rig's name: both would be merged by every
// monitor (the name is the DDS key). Warned here, on the other rig, and at the monitors, whose
// checks refuse the run (unique_rig_name, docs/monitor.md).
void TelemetryPump::check_name_collisions() {
  for (const auto& other : rig_topics_->take_name_collisions()) {
    const std::string text = fmt::format(
        "another rig named '{}' is on this DDS domain: host {}, pid {}, instance {:016x} "
        "(this rig: instance {:016x}); monitors cannot tell the two apart",
        monitor::view(other.rig_name), monitor::view(other.host), other.pid, other.instance_id,
        rig_topics_->instance_id());
    spdlog::warn("{}", text);
    ++name_collisions_;
    monitor::EventSample e;
    e.time_ns = rt::monotonic_ns();
    monitor::set_fixed(e.kind, "duplicate_rig_name");
    monitor::set_fixed(e.text, text);
    rig_topics_->publish(e);
  }
}

void TelemetryPump::run() {
  // The port table first: a monitor names the columns of the run's first samples with it.
  if (rig_topics_ != nullptr && ports_) {
    if (!rig_topics_->publish(*ports_)) spdlog::warn("telemetry: cannot publish the port table");
  }
  // Polling at 1 ms keeps at most ~10 samples in the queue at 10 kHz, far below its capacity,
  // and keeps the loop thread free of any wake-up signalling (a futex would be a lock).
  auto next_collision_check = std::chrono::steady_clock::now();
  while (!stop_.load()) {
    drain();
    if (rig_topics_ != nullptr && std::chrono::steady_clock::now() >= next_collision_check) {
      check_name_collisions();
      next_collision_check += kCollisionCheckPeriod;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  drain();
  if (log_drain_) log_drain_->flush();
}

}  // namespace hil::rig
