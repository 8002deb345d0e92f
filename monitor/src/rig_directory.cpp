#include "hil/monitor/rig_directory.hpp"

#include <utility>

namespace hil::monitor {

namespace {

nlohmann::json ports_json(const PortSample* ports, std::size_t n) {
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) {
    a.push_back({{"name", std::string(view(ports[i].name))},
                 {"kind", ports[i].kind},
                 {"unit", std::string(view(ports[i].unit))},
                 {"scale", ports[i].scale},
                 {"zero_code", ports[i].zero_code},
                 {"sign", ports[i].sign}});
  }
  return a;
}

nlohmann::json port_table_json(const PortTableSample& t) {
  nlohmann::json states = nlohmann::json::array();
  for (std::size_t i = 0; i < t.state_count; ++i)
    states.push_back(std::string(view(t.state_names[i])));
  return {{"plant", std::string(view(t.plant))},
          {"port_table_hash", t.port_table_hash},
          {"states", states},
          {"sensors", ports_json(t.sensors.data(), t.sensor_count)},
          {"actuators", ports_json(t.actuators.data(), t.actuator_count)}};
}

nlohmann::json sequence_json(const SequenceTracker& q) {
  return {{"received", q.received()},
          {"gap_events", q.gap_events()},
          {"missing", q.missing()},
          {"duplicates", q.duplicates()}};
}

}  // namespace

RigDirectory::RigDirectory(std::string rig_filter) : filter_(std::move(rig_filter)) {}

RigInfo& RigDirectory::rig(std::string_view name) {
  auto it = rigs_.find(name);
  if (it == rigs_.end()) it = rigs_.emplace(std::string(name), RigInfo{}).first;
  return it->second;
}

bool RigDirectory::accept(const RigStatusSample& s) {
  if (!watches(view(s.rig_name))) return ++ignored_, false;
  RigInfo& r = rig(view(s.rig_name));
  // A restarted rig begins again at seq 0: a new pid resets the accounting.
  if (r.status && r.status->pid != s.pid) r.status_seq = SequenceTracker{};
  r.status_seq.observe(s.seq);
  r.status = s;
  return true;
}

bool RigDirectory::accept(const TimingStatisticsSample& s) {
  if (!watches(view(s.rig_name))) return ++ignored_, false;
  RigInfo& r = rig(view(s.rig_name));
  r.timing_seq.observe(s.seq);
  if (!r.timing || s.seq >= r.timing->seq) r.timing = s;
  return true;
}

bool RigDirectory::accept(const LinkStatisticsSample& s) {
  if (!watches(view(s.rig_name))) return ++ignored_, false;
  RigInfo& r = rig(view(s.rig_name));
  r.link_seq.observe(s.seq);
  if (!r.link || s.seq >= r.link->seq) r.link = s;
  return true;
}

bool RigDirectory::accept(const EventSample& e) {
  if (!watches(view(e.rig_name))) return ++ignored_, false;
  RigInfo& r = rig(view(e.rig_name));
  r.event_seq[std::string(view(e.source))].observe(e.seq);
  ++r.events_total;
  if (r.events.size() == kMaxEvents) r.events.erase(r.events.begin());
  r.events.push_back(e);
  return true;
}

bool RigDirectory::accept(const PortTableSample& t) {
  std::string error = validate(t);
  if (!error.empty()) {
    ++rejected_port_tables_;
    last_rejection_ = std::move(error);
    return false;
  }
  if (!watches(view(t.rig_name))) return ++ignored_, false;
  rig(view(t.rig_name)).ports = t;
  return true;
}

nlohmann::json RigDirectory::report_json() const {
  nlohmann::json rigs = nlohmann::json::object();
  for (const auto& [name, r] : rigs_) {
    nlohmann::json j;
    j["status"] = r.status ? nlohmann::json(std::string(view(r.status->state))) : nullptr;
    if (r.status) {
      j["config"] = {{"host", std::string(view(r.status->host))},
                     {"pid", r.status->pid},
                     {"plant", std::string(view(r.status->plant))},
                     {"link", std::string(view(r.status->link))},
                     {"dut_command", std::string(view(r.status->dut_command))},
                     {"loop_rate_hz", r.status->loop_rate_hz},
                     {"sensor_rate_hz", r.status->sensor_rate_hz},
                     {"telemetry_rate_hz", r.status->telemetry_rate_hz},
                     {"duration_s", r.status->duration_s}};
    }
    j["ports"] = r.ports ? port_table_json(*r.ports) : nlohmann::json(nullptr);
    j["timing_samples"] = sequence_json(r.timing_seq);
    j["link_samples"] = sequence_json(r.link_seq);
    if (r.timing) {
      const auto& t = *r.timing;
      j["last_timing"] = {{"overruns_total", t.overruns_total},
                          {"cycles_total", t.cycles_total},
                          {"wakeup_max_total_ns", t.wakeup_max_total_ns},
                          {"telemetry_queue_drops", t.telemetry_queue_drops},
                          {"telemetry_published", t.telemetry_published},
                          {"snapshot_queue_drops", t.snapshot_queue_drops}};
    }
    if (r.link) {
      const auto& l = *r.link;
      j["last_link"] = {{"frames_sent", l.frames_sent},
                        {"frames_received", l.frames_received},
                        {"frames_bad", l.frames_bad},
                        {"actuator_frames", l.actuator_frames},
                        {"actuator_frames_lost", l.actuator_frames_lost},
                        {"dut_latency_p99_ns", l.dut_latency_p99_ns},
                        {"dut_period_p50_ns", l.dut_period_p50_ns}};
    }
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : r.events) {
      events.push_back({{"kind", std::string(view(e.kind))},
                        {"source", std::string(view(e.source))},
                        {"seq", e.seq},
                        {"check", std::string(view(e.check))},
                        {"value", e.value},
                        {"limit", e.limit},
                        {"sim_time_s", e.sim_time_s},
                        {"text", std::string(view(e.text))}});
    }
    j["events"] = events;
    j["events_total"] = r.events_total;
    uint64_t event_gaps = 0;
    for (const auto& [source, q] : r.event_seq) event_gaps += q.missing();
    j["event_missing"] = event_gaps;
    j["check_violations"] = r.check_violations;
    rigs[name] = j;
  }
  return {{"rigs", rigs},
          {"ignored", ignored_},
          {"rejected_port_tables", rejected_port_tables_},
          {"last_rejection", last_rejection_}};
}

}  // namespace hil::monitor
