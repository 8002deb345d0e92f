#include "hil/monitor/live_view.hpp"

#include <map>
#include <set>

#include <fmt/format.h>

namespace hil::monitor {

namespace {

std::string ms_or_dash(bool valid, int64_t ns) {
  return valid ? fmt::format("{:.2f}", static_cast<double>(ns) / 1e6) : std::string("-");
}

// The port table's plant (validated), else the status's, else "?".
std::string plant_of(const RigInfo* r) {
  if (r != nullptr && r->ports) return std::string(view(r->ports->plant));
  if (r != nullptr && r->status && !view(r->status->plant).empty())
    return std::string(view(r->status->plant));
  return "?";
}

}  // namespace

std::string render_live_view(const std::vector<std::pair<std::string, WindowSummary>>& windows,
                             const RigDirectory& rigs, double elapsed_s, bool ansi) {
  std::map<std::string, const WindowSummary*> by_rig;
  for (const auto& [name, w] : windows) by_rig[name] = &w;
  std::set<std::string> names;
  for (const auto& [name, w] : windows) names.insert(name);
  for (const auto& [name, r] : rigs.rigs()) names.insert(name);

  std::string out = ansi ? "\x1b[H\x1b[2J" : "";
  out += fmt::format("hil-monitor  {:.0f} s  {} rig(s)\n", elapsed_s, names.size());
  out += fmt::format(
      "{:<20} {:<8} {:<17} {:>8} {:>9} {:>7} {:>7} {:>8} {:>6} {:>15} {:>7} {:>7} {:>7} "
      "{:>5} {}\n",
      "RIG", "STATE", "PLANT", "TLM Hz", "SEQ", "GAPS", "|ANG|deg", "WAKEmax", "OVR/s",
      "FRAMES s/r/bad", "DUTp99", "PERp50", "PERp99", "CHK", "LAST EVENT");
  static const WindowSummary kNone{};
  for (const auto& name : names) {
    const auto wit = by_rig.find(name);
    const WindowSummary& w = wit != by_rig.end() ? *wit->second : kNone;
    const auto rit = rigs.rigs().find(name);
    const RigInfo* r = rit != rigs.rigs().end() ? &rit->second : nullptr;
    // "lost": its status writer vanished without "stopped"; "dup": two rigs share the name.
    std::string state =
        r != nullptr && r->status ? std::string(view(r->status->state)) : std::string("?");
    if (r != nullptr && r->lost_now()) state = "lost";
    if (r != nullptr && r->duplicate_name) state = "dup";
    const LinkStatisticsSample* l = r != nullptr && r->link ? &*r->link : nullptr;
    const TimingStatisticsSample* t = r != nullptr && r->timing ? &*r->timing : nullptr;
    std::string last_event = "-";
    if (r != nullptr && !r->last_violation.empty()) {
      last_event = r->last_violation;
    } else if (r != nullptr && !r->events.empty()) {
      last_event = std::string(view(r->events.back().kind));
    }
    out += fmt::format(
        "{:<20} {:<8} {:<17} {:>8.1f} {:>9} {:>7} {:>7} {:>8} {:>6} {:>15} {:>7} {:>7} {:>7} {:>5} "
        "{}\n",
        name.substr(0, 20), state, plant_of(r).substr(0, 17), w.rate_hz, w.last_seq,
        w.missing_total,
        w.has_angle ? fmt::format("{:.2f}", w.max_abs_angle_deg) : std::string("-"),
        fmt::format("{:.0f}us", static_cast<double>(w.wakeup_latency_max_ns) / 1e3),
        t != nullptr ? fmt::format("{}", t->overruns_interval) : std::string("-"),
        l != nullptr ? fmt::format("{}/{}/{}", l->frames_sent, l->frames_received, l->frames_bad)
                     : fmt::format("{}/{}/{}", w.frames_sent, w.frames_received, w.frames_bad),
        ms_or_dash(l != nullptr && l->dut_latency_count > 0, l ? l->dut_latency_p99_ns : 0),
        ms_or_dash(l != nullptr && l->dut_period_count > 0, l ? l->dut_period_p50_ns : 0),
        ms_or_dash(l != nullptr && l->dut_period_count > 0, l ? l->dut_period_p99_ns : 0),
        r != nullptr ? fmt::format("{}", r->check_violations) : std::string("0"),
        last_event.substr(0, 60));
  }
  return out;
}

}  // namespace hil::monitor
