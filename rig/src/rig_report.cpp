#include "hil/rig/rig_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hil::rig {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

template <class Histogram>
nlohmann::json histogram_json(const Histogram& h) {
  return {{"count", h.count()},
          {"min_us", static_cast<double>(h.min_ns()) / 1e3},
          {"mean_us", h.mean_ns() / 1e3},
          {"p50_us", static_cast<double>(h.percentile_ns(0.50)) / 1e3},
          {"p99_us", static_cast<double>(h.percentile_ns(0.99)) / 1e3},
          {"p999_us", static_cast<double>(h.percentile_ns(0.999)) / 1e3},
          {"max_us", static_cast<double>(h.max_ns()) / 1e3}};
}

}  // namespace

nlohmann::json make_report(const RunDescription& run, const RigLoopResults& loop,
                           const rt::LoopStats& timing, const link::LinkStats& link,
                           const TelemetryFigures& telemetry, const RigEventLog& events,
                           const RigLoopConfig& loop_config) {
  nlohmann::json j;
  j["rig"] = {{"name", run.rig_name},
              {"plant", run.plant},
              {"plant_config", run.plant_config},
              {"link", run.link},
              {"link_path", run.link_path},
              {"dut_command", run.dut_command},
              {"duration_s", run.duration_s},
              {"loop_rate_hz", run.loop_rate_hz},
              {"sensor_rate_hz", run.sensor_rate_hz},
              {"telemetry_rate_hz", run.telemetry_rate_hz},
              {"initial_angle_deg", run.initial_angle_rad * kRadToDeg},
              {"rt_fully_granted", run.rt_fully_granted},
              {"rt_notes", run.rt_notes},
              {"loop_thread_id", run.loop_thread_id}};
  // The judged quantity in its report unit; the *_deg keys (which tests, the soak and the qemu
  // scripts read) carry the same figures while every plant judges an angle.
  const double scale = run.judged_report_scale;
  j["balance"] = {{"plant_started", loop.plant_started},
                  {"plant_time_s", loop.plant_time_s},
                  {"quantity", run.judged_quantity},
                  {"unit", run.judged_unit},
                  {"judged", loop_config.judged != nullptr},
                  {"threshold", loop_config.judged_threshold * scale},
                  {"max_abs_window", loop.max_abs_angle_window_rad * scale},
                  {"max_abs", loop.max_abs_angle_rad * scale},
                  {"threshold_deg", loop_config.judged_threshold * kRadToDeg},
                  {"window_start_s", loop_config.settle_window_start_s},
                  {"max_abs_angle_window_deg", loop.max_abs_angle_window_rad * kRadToDeg},
                  {"max_abs_angle_deg", loop.max_abs_angle_rad * kRadToDeg},
                  // -1 when the quantity never exceeded the threshold
                  {"last_time_above_threshold_s", loop.last_time_above_threshold_s}};
  // The plant's further quantities: {key: {name, unit, max_abs}} (a count: its final value).
  j["plant_quantities"] = nlohmann::json::object();
  for (std::size_t i = 0; i < run.reported.size() && i < loop.reported_max_abs.size(); ++i) {
    const auto& q = run.reported[i];
    j["plant_quantities"][q.key] = {{"name", q.name},
                                    {"unit", q.unit},
                                    {"is_count", q.is_count},
                                    {"max_abs", loop.reported_max_abs[i]}};
  }
  j["loop"] = {{"cycles", timing.cycles},
               {"overruns", timing.overruns},
               {"skipped_periods", timing.skipped_periods},
               {"plant_steps", loop.plant_steps},
               {"wakeup_latency", histogram_json(timing.wakeup_latency)},
               {"exec_time", histogram_json(timing.exec_time)}};
  j["link"] = {{"frames_sent", link.frames_sent},
               {"frames_received", link.frames_received},
               {"frames_bad", link.decode.errors()},
               {"crc_errors", link.decode.crc_errors},
               {"cobs_errors", link.decode.cobs_errors},
               {"length_errors", link.decode.length_errors},
               {"unknown_type", link.decode.unknown_type},
               {"version_errors", link.decode.version_errors},
               {"oversize", link.decode.oversize},
               {"tx_dropped", link.tx_dropped},
               {"hangups", link.hangups},
               {"reconnects", link.reconnects},
               {"bytes_sent", link.bytes_sent},
               {"bytes_received", link.bytes_received},
               // Frames only a rig sends, received: a looped-back link (link_looped_back).
               {"own_role_heartbeats", loop.own_role_heartbeats},
               {"sensor_frames_received", loop.sensor_frames_received}};
  nlohmann::json dut = histogram_json(loop.dut_latency);
  dut["actuator_frames"] = loop.actuator_frames;
  dut["unmatched_actuator_frames"] = loop.unmatched_actuator_frames;
  dut["stale_answers"] = loop.stale_answers;  // answers to frames older than the DUT timeout
  dut["heartbeats_received"] = loop.heartbeats_received;
  dut["uptime_sequences"] = loop.dut_uptime_sequences;
  dut["sensor_frames_sent"] = loop.sensor_frames;
  j["dut_latency"] = dut;
  j["telemetry"] = {{"enabled", telemetry.enabled},
                    {"pushed", telemetry.pushed},
                    {"queue_drops", telemetry.queue_drops},
                    {"published", telemetry.published},
                    {"publish_errors", telemetry.publish_errors}};
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : events.kept()) {
    // Packed values (two figures in one, rig_event.hpp) are no duration: 0 ms, the description
    // says what they are.
    const bool packed = e.kind == RigEventKind::kDutWrongPlant ||
                        e.kind == RigEventKind::kDutRestarted ||
                        e.kind == RigEventKind::kDutSecondPeer ||
                        e.kind == RigEventKind::kFaultStart || e.kind == RigEventKind::kFaultEnd;
    ev.push_back({{"kind", to_string(e.kind)},
                  {"sim_time_s", e.sim_time_s},
                  {"time_ns", e.time_ns},
                  {"value_ms", packed ? 0.0 : static_cast<double>(e.value) / 1e6},
                  {"description", describe(e)}});
  }
  j["events"] = ev;  // the first and the last RigEventLog::kKeep events
  nlohmann::json counts = nlohmann::json::object();
  for (std::size_t k = 0; k < RigEventLog::kKinds; ++k) {
    const auto kind = static_cast<RigEventKind>(k);
    counts[to_string(kind)] = events.count(kind);
  }
  j["event_counts"] = counts;
  j["events_total"] = events.total();
  j["events_not_listed"] = events.dropped();
  return j;
}

std::string report_to_text(const nlohmann::json& r) {
  const auto& b = r["balance"];
  const auto& l = r["loop"];
  const auto& w = l["wakeup_latency"];
  const auto& x = l["exec_time"];
  const auto& k = r["link"];
  const auto& d = r["dut_latency"];
  const auto& t = r["telemetry"];
  std::string s;
  s += fmt::format("hil-rig report: rig '{}', plant {} ({}), link {} {}\n",
                   r["rig"]["name"].get<std::string>(), r["rig"]["plant"].get<std::string>(),
                   r["rig"]["plant_config"].get<std::string>(), r["rig"]["link"].get<std::string>(),
                   r["rig"]["link_path"].get<std::string>());
  s += fmt::format("  real-time   : {}\n", r["rig"]["rt_fully_granted"].get<bool>()
                                               ? "all requests granted"
                                               : "NOT fully granted (figures are not real-time)");
  // Reports written before the judged quantity was named have only the *_deg keys.
  const std::string quantity = b.value("quantity", std::string("angle"));
  const std::string unit = b.value("unit", std::string("deg"));
  // A run that ended (or was interrupted) before the settle window has no window figure.
  const double window_start_s = b["window_start_s"].get<double>();
  const std::string window =
      b["plant_time_s"].get<double>() < window_start_s
          ? std::string("not reached (the run ended before it)")
          : fmt::format("{:.3f} {}",
                        b.value("max_abs_window", b["max_abs_angle_window_deg"].get<double>()),
                        unit);
  s += fmt::format(
      "  balance     : start {:.2f} deg; max |{}| after t={:.1f} s: {}; "
      "last above {:.2f} {} at t={:.3f} s; plant time {:.3f} s\n",
      r["rig"]["initial_angle_deg"].get<double>(), quantity, window_start_s, window,
      b.value("threshold", b["threshold_deg"].get<double>()), unit,
      b["last_time_above_threshold_s"].get<double>(), b["plant_time_s"].get<double>());
  if (r.contains("plant_quantities") && !r["plant_quantities"].empty()) {
    std::string line;
    for (const auto& [key, q] : r["plant_quantities"].items()) {
      if (!line.empty()) line += "; ";
      line +=
          q["is_count"].get<bool>()
              ? fmt::format("{}: {:.0f}", q["name"].get<std::string>(), q["max_abs"].get<double>())
              : fmt::format("max |{}| {:.4g} {}", q["name"].get<std::string>(),
                            q["max_abs"].get<double>(), q["unit"].get<std::string>());
    }
    s += "  plant       : " + line + "\n";
  }
  s += fmt::format("  loop        : {} cycles at {:.0f} Hz, overruns {}, skipped periods {}\n",
                   l["cycles"].get<uint64_t>(), r["rig"]["loop_rate_hz"].get<double>(),
                   l["overruns"].get<uint64_t>(), l["skipped_periods"].get<uint64_t>());
  s += fmt::format("  wake-up lat.: p50 {:.0f} us, p99 {:.0f} us, p99.9 {:.0f} us, max {:.0f} us\n",
                   w["p50_us"].get<double>(), w["p99_us"].get<double>(), w["p999_us"].get<double>(),
                   w["max_us"].get<double>());
  s += fmt::format("  exec time   : p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us\n",
                   x["p50_us"].get<double>(), x["p99_us"].get<double>(), x["max_us"].get<double>());
  s += fmt::format(
      "  frames      : sent {}, received {}, bad {}, tx dropped {}, hang-ups {}, "
      "reconnects {}\n",
      k["frames_sent"].get<uint64_t>(), k["frames_received"].get<uint64_t>(),
      k["frames_bad"].get<uint64_t>(), k["tx_dropped"].get<uint64_t>(),
      k["hangups"].get<uint64_t>(), k["reconnects"].get<uint64_t>());
  s += fmt::format(
      "  DUT latency : p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us over {} answers "
      "(resolution: one loop period)\n",
      d["p50_us"].get<double>(), d["p99_us"].get<double>(), d["max_us"].get<double>(),
      d["count"].get<uint64_t>());
  s += fmt::format("  telemetry   : {} samples pushed, {} queue drops, {} published, {} errors\n",
                   t["pushed"].get<uint64_t>(), t["queue_drops"].get<uint64_t>(),
                   t["published"].get<uint64_t>(), t["publish_errors"].get<uint64_t>());
  const std::size_t first_block = std::min<std::size_t>(r["events"].size(), RigEventLog::kKeep);
  std::size_t i = 0;
  for (const auto& e : r["events"]) {
    if (i++ == first_block && r.value("events_not_listed", uint64_t{0}) > 0) {
      s += fmt::format("  event       : ... {} events not listed (counts: {})\n",
                       r["events_not_listed"].get<uint64_t>(), r["event_counts"].dump());
    }
    s += fmt::format("  event       : {} at t_sim={:.3f} s{}\n", e["kind"].get<std::string>(),
                     e["sim_time_s"].get<double>(),
                     e["value_ms"].get<double>() > 0
                         ? fmt::format(" ({:.1f} ms)", e["value_ms"].get<double>())
                         : std::string());
  }
  return s;
}

}  // namespace hil::rig
