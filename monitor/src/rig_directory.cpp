#include "hil/monitor/rig_directory.hpp"

#include <utility>

#include <fmt/format.h>

#include "hil/rt/clock.hpp"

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

bool RigInfo::lost_now() const {
  if (!status) return false;
  const auto it = instances.find(status->instance_id);
  return it != instances.end() && it->second.gone && it->second.state != "stopped";
}

namespace {
std::string describe(uint64_t id, const RigInstance& i) {
  return fmt::format("instance {:016x} (host {}, pid {})", id, i.host, i.pid);
}
}  // namespace

void RigDirectory::raise(RigInfo& r, std::string_view rig, const char* kind,
                         const std::string& text) {
  EventSample e;
  set_fixed(e.rig_name, rig);
  set_fixed(e.source, "monitor");
  e.seq = alerts_.size();
  e.time_ns = rt::monotonic_ns();
  set_fixed(e.kind, kind);
  set_fixed(e.check, std::string_view(kind) == std::string_view("rig_lost") ? "rig_alive"
                                                                            : "unique_rig_name");
  set_fixed(e.text, text);
  ++r.events_total;
  if (r.events.size() == kMaxEvents) r.events.erase(r.events.begin());
  r.events.push_back(e);
  alerts_.push_back(e);
}

std::vector<EventSample> RigDirectory::take_alerts() {
  std::vector<EventSample> out;
  out.swap(alerts_);
  return out;
}

bool RigDirectory::accept(const RigStatusSample& s) {
  if (!watches(view(s.rig_name))) return ++ignored_, false;
  const std::string_view name = view(s.rig_name);
  RigInfo& r = rig(name);
  // A restarted rig (a new instance) begins again at seq 0: the accounting restarts.
  if (r.status && r.status->instance_id != s.instance_id) r.status_seq = SequenceTracker{};
  r.status_seq.observe(s.seq);
  r.status = s;
  RigInstance& mine = r.instances[s.instance_id];
  mine.writer_handle = s.writer_handle;
  mine.state = std::string(view(s.state));
  mine.host = std::string(view(s.host));
  mine.pid = s.pid;
  if (mine.state == "stopped" || r.duplicate_name) return true;
  for (const auto& [id, other] : r.instances) {
    if (id == s.instance_id || other.gone || other.state == "stopped") continue;
    r.duplicate_name = true;
    r.duplicate_text = fmt::format("two rigs named '{}' on this domain: {} and {}", name,
                                   describe(id, other), describe(s.instance_id, mine));
    raise(r, name, "duplicate_rig_name", r.duplicate_text);
    break;
  }
  return true;
}

void RigDirectory::writers_gone(const std::vector<uint64_t>& handles) {
  for (const uint64_t h : handles) {
    for (auto& [name, r] : rigs_) {
      for (auto& [id, inst] : r.instances) {
        if (inst.writer_handle != h || inst.gone) continue;
        inst.gone = true;
        if (inst.state == "stopped") continue;
        r.lost = true;
        r.lost_text = fmt::format(
            "rig '{}' lost: {} stopped sending (no status for its liveliness lease) while {}", name,
            describe(id, inst), inst.state);
        raise(r, name, "rig_lost", r.lost_text);
      }
    }
  }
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
    j["lost"] = r.lost;
    j["lost_text"] = r.lost_text;
    j["duplicate_name"] = r.duplicate_name;
    j["duplicate_text"] = r.duplicate_text;
    nlohmann::json instances = nlohmann::json::array();
    for (const auto& [id, inst] : r.instances) {
      instances.push_back({{"instance_id", fmt::format("{:016x}", id)},
                           {"host", inst.host},
                           {"pid", inst.pid},
                           {"state", inst.state},
                           {"gone", inst.gone}});
    }
    j["instances"] = instances;
    rigs[name] = j;
  }
  return {{"rigs", rigs},
          {"ignored", ignored_},
          {"rejected_port_tables", rejected_port_tables_},
          {"last_rejection", last_rejection_}};
}

}  // namespace hil::monitor
