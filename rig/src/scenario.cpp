#include "hil/rig/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string_view>

#include "hil/link/frame_codec.hpp"
#include "hil/rt/toml_config.hpp"

namespace hil::rig {
namespace {

using rt::config::Range;
using rt::config::TomlReader;

// What each [[event]] kind takes beside kind, at_s, duration_s and description: its value key
// (with the unit in its name) and range, and whether it names a channel.
struct EventKindSpec {
  FaultKind kind;
  std::string_view value_key;  // "" = no value
  Range range;
  bool value_required;
  std::string_view channel;  // "sensor", "actuator" (optional: all), "load", "parameter", ""
};

constexpr double kBig = 2147483647.0;
constexpr std::array kEventKinds = {
    EventKindSpec{FaultKind::kSensorStuck, "value_counts", Range::closed(-kBig, kBig), false,
                  "sensor"},
    EventKindSpec{FaultKind::kSensorOffset, "offset_counts", Range::closed(-kBig, kBig), true,
                  "sensor"},
    EventKindSpec{FaultKind::kSensorGain, "gain", Range::closed(-100, 100), true, "sensor"},
    EventKindSpec{FaultKind::kSensorNoise, "sigma_counts", Range::left_open(0, 1e6), true,
                  "sensor"},
    EventKindSpec{FaultKind::kSensorSpike, "spike_counts", Range::closed(-kBig, kBig), true,
                  "sensor"},
    EventKindSpec{FaultKind::kSensorDropout, "", {}, false, "sensor"},
    EventKindSpec{FaultKind::kEncoderLostCounts, "lost_counts", Range::closed(-1e9, 1e9), true,
                  "sensor"},
    EventKindSpec{FaultKind::kSensorSaturation, "limit_counts", Range::left_open(0, kBig), true,
                  "sensor"},
    EventKindSpec{FaultKind::kSensorBiasDrift, "drift_counts_per_s", Range::closed(-1e9, 1e9), true,
                  "sensor"},
    EventKindSpec{FaultKind::kDutyClamp, "limit_duty", Range::closed(0, 1), true, "actuator"},
    EventKindSpec{FaultKind::kDutyDeadZone, "dead_zone_duty", Range::left_open(0, 1), true,
                  "actuator"},
    EventKindSpec{FaultKind::kDutyStuck, "stuck_duty", Range::closed(-1, 1), false, "actuator"},
    EventKindSpec{FaultKind::kDutyInverted, "", {}, false, "actuator"},
    EventKindSpec{FaultKind::kDutyDelay, "delay_cycles",
                  Range::closed(1, FaultTimeline::kMaxDelayCycles - 1), true, "actuator"},
    EventKindSpec{FaultKind::kMotorDisconnected, "", {}, false, "actuator"},
    EventKindSpec{FaultKind::kDutyPrbs, "amplitude_duty", Range::left_open(0, 1), true, "actuator"},
    EventKindSpec{FaultKind::kLinkDrop, "drop", Range::closed(1, 1e6), true, ""},
    EventKindSpec{FaultKind::kLinkDelay, "delay_ms", Range::left_open(0, 1000), true, ""},
    EventKindSpec{FaultKind::kLinkCorrupt, "every", Range::closed(1, 1e6), false, ""},
    EventKindSpec{FaultKind::kLinkDuplicate, "", {}, false, ""},
    EventKindSpec{FaultKind::kLinkReorder, "", {}, false, ""},
    EventKindSpec{FaultKind::kLinkGarbage, "bytes",
                  Range::closed(static_cast<double>(link::kMinEncodedFrameSize), 65536), true, ""},
    EventKindSpec{FaultKind::kLinkDown, "", {}, false, ""},
    // The load's unit is its name's (pendulum_torque_Nm: N m; cart_force_N: N).
    EventKindSpec{FaultKind::kLoadStep, "load", Range::closed(-1e6, 1e6), true, "load"},
    EventKindSpec{FaultKind::kLoadImpulse, "impulse", Range::closed(-1e6, 1e6), true, "load"},
    // The parameter's own range (Plant::parameters) is checked against the plant at compile time.
    EventKindSpec{FaultKind::kParameterChange, "value", Range::closed(-1e6, 1e6), true,
                  "parameter"},
};

// An impulse without a duration_s is spread over 10 ms (a hammer tap on a 10 kHz plant: 100
// steps, short against the pendulum's dynamics, long against the plant step).
constexpr double kDefaultImpulseDurationS = 0.01;

std::vector<std::string_view> event_kind_names() {
  std::vector<std::string_view> names;
  for (const auto& k : kEventKinds) names.push_back(to_string(k.kind));
  return names;
}

constexpr std::array<std::string_view, 3> kDirections = {"both", "to_dut", "from_dut"};

// The keys one table may hold; anything else is an unknown key naming the allowed ones.
void reject_unknown_keys(const TomlReader& r, const toml::table& t, const std::string& prefix,
                         const std::vector<std::string_view>& allowed) {
  for (const auto& [k, node] : t) {
    if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
    std::string list;
    for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    r.fail(prefix + "." + std::string(k.str()), nullptr, "unknown key", "keys here: " + list);
  }
}

ScenarioEvent read_event(const TomlReader& r, std::size_t index, double duration_s) {
  ScenarioEvent e;
  e.key = fmt::format("event[{}]", index);
  const auto* table = r.root().at_path(e.key).as_table();
  if (table == nullptr) r.fail(e.key, nullptr, "not a table", "[[event]] tables");
  const auto names = event_kind_names();
  const std::size_t k = *r.choice(e.key + ".kind", names, true);
  const EventKindSpec& spec = kEventKinds[k];
  e.kind = spec.kind;
  std::vector<std::string_view> allowed = {"kind", "at_s", "duration_s", "description"};
  if (!spec.value_key.empty()) allowed.push_back(spec.value_key);
  if (!spec.channel.empty()) allowed.push_back("channel");
  if (is_link_fault(spec.kind)) allowed.push_back("direction");
  if (spec.kind == FaultKind::kLinkDrop) allowed.push_back("of");
  if (spec.kind == FaultKind::kLinkDown) allowed.push_back("hang_up");
  if (spec.kind == FaultKind::kDutyPrbs) allowed.push_back("hold_s");
  reject_unknown_keys(r, *table, e.key, allowed);
  const double end = duration_s > 0 ? duration_s : 1e6;
  e.at_s = *r.number(e.key + ".at_s", Range::closed(0, end), true);
  if (spec.kind == FaultKind::kLinkGarbage || spec.kind == FaultKind::kSensorSpike) {
    if (table->contains("duration_s"))
      r.fail(e.key + ".duration_s", nullptr, "not allowed for " + std::string(names[k]),
             "no duration (the event is instantaneous)");
  } else {
    e.duration_s = r.number(e.key + ".duration_s", Range::left_open(0, 1e6)).value_or(-1);
  }
  if (!spec.value_key.empty()) {
    e.value = r.number(e.key + "." + std::string(spec.value_key), spec.range, spec.value_required);
  }
  if (spec.channel == "sensor" || spec.channel == "load" || spec.channel == "parameter")
    e.channel = *r.string(e.key + ".channel", true);
  if (spec.channel == "actuator") e.channel = r.string(e.key + ".channel").value_or("");
  if (is_link_fault(spec.kind)) {
    e.direction =
        static_cast<LinkDirection>(r.choice(e.key + ".direction", kDirections).value_or(0));
  }
  if (spec.kind == FaultKind::kLinkDrop) {
    e.count = static_cast<uint32_t>(*e.value);
    e.of = static_cast<uint32_t>(*r.number(e.key + ".of", Range::closed(*e.value, 1e6), true));
  }
  if (spec.kind == FaultKind::kLinkCorrupt) {
    e.count = static_cast<uint32_t>(e.value.value_or(1));
    if (e.direction == LinkDirection::kFromDut)
      r.fail(e.key + ".direction", nullptr, "link_corrupt corrupts frames to the DUT only",
             "\"to_dut\" | \"both\"");
  }
  if (spec.kind == FaultKind::kLinkDown) {
    e.hang_up = r.boolean(e.key + ".hang_up").value_or(false);
    if (e.hang_up && e.direction != LinkDirection::kBoth)
      r.fail(e.key + ".direction", nullptr, "a hang-up cuts both directions", "\"both\"");
  }
  if (spec.kind == FaultKind::kLinkGarbage) e.count = static_cast<uint32_t>(*e.value);
  if (spec.kind == FaultKind::kDutyDelay) e.count = static_cast<uint32_t>(*e.value);
  if (spec.kind == FaultKind::kLinkDelay) e.delay_ms = *e.value;
  if (spec.kind == FaultKind::kDutyPrbs) {
    e.hold_s = r.number(e.key + ".hold_s", Range::left_open(0, 10)).value_or(0.01);
  }
  e.description = r.string(e.key + ".description").value_or("");
  return e;
}

struct CriterionKindSpec {
  CriterionKind kind;
  std::string_view limit_key;
  Range range;
  bool required;
  double default_limit;
};
constexpr std::array kCriterionKinds = {
    CriterionKindSpec{CriterionKind::kSettle, "tolerance", Range::left_open(0, 1e9), true, 0},
    CriterionKindSpec{CriterionKind::kBound, "limit", Range::left_open(0, 1e9), true, 0},
    CriterionKindSpec{CriterionKind::kEndState, "tolerance", Range::left_open(0, 1e9), true, 0},
    CriterionKindSpec{CriterionKind::kMustFall, "threshold", Range::left_open(0, 1e9), true, 0},
    CriterionKindSpec{CriterionKind::kMustTrip, "hold_s", Range::left_open(0, 1e6), false, 0.5},
    CriterionKindSpec{CriterionKind::kDutLatency, "p99_ms", Range::left_open(0, 1e6), true, 0},
    CriterionKindSpec{CriterionKind::kDutPeriod, "tolerance_ms", Range::left_open(0, 1e6), true, 0},
    CriterionKindSpec{CriterionKind::kFrameLoss, "max_ratio", Range::closed(0, 1), true, 0},
    CriterionKindSpec{CriterionKind::kLinkErrors, "max_frames", Range::closed(0, 1e12), false, 0},
    CriterionKindSpec{CriterionKind::kOverruns, "max_overruns", Range::closed(0, 1e12), true, 0},
};

CriterionSpec read_criterion(const TomlReader& r, std::size_t index, double duration_s) {
  const std::string key = fmt::format("criterion[{}]", index);
  const auto* table = r.root().at_path(key).as_table();
  if (table == nullptr) r.fail(key, nullptr, "not a table", "[[criterion]] tables");
  std::vector<std::string_view> names;
  for (const auto& k : kCriterionKinds) names.push_back(to_string(k.kind));
  const CriterionKindSpec& spec = kCriterionKinds[*r.choice(key + ".kind", names, true)];
  CriterionSpec c;
  c.kind = spec.kind;
  std::vector<std::string_view> allowed = {"kind", "name", spec.limit_key};
  const bool on_quantity = c.kind <= CriterionKind::kMustFall;
  if (on_quantity) allowed.push_back("quantity");
  if (c.kind == CriterionKind::kSettle || c.kind == CriterionKind::kBound)
    allowed.push_back("from_s");
  if (c.kind == CriterionKind::kDutPeriod) allowed.push_back("nominal_ms");
  reject_unknown_keys(r, *table, key, allowed);
  c.name = r.string(key + ".name").value_or(to_string(c.kind));
  c.quantity = r.string(key + ".quantity").value_or("");
  const double limit = r.number(key + "." + std::string(spec.limit_key), spec.range, spec.required)
                           .value_or(spec.default_limit);
  if (c.kind == CriterionKind::kMustTrip) {
    c.hold_s = limit;
  } else {
    c.limit = limit;
  }
  const double end = duration_s > 0 ? duration_s : 1e6;
  // settle: from the second half by default; bound: the whole run.
  c.from_s = r.number(key + ".from_s", Range::closed(0, end))
                 .value_or(c.kind == CriterionKind::kSettle ? end / 2 : 0.0);
  if (c.kind == CriterionKind::kDutPeriod) {
    c.nominal_ms = *r.number(key + ".nominal_ms", Range::left_open(0, 1e6), true);
  }
  return c;
}

// One reader for the array of tables `name` (or none): each element's index.
std::size_t array_size(const TomlReader& r, const char* name) {
  const toml::node* n = r.root().get(name);
  if (n == nullptr) return 0;
  const auto* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables())
    r.fail(name, n, "wrong type", std::string("[[") + name + "]] tables");
  return a->size();
}

void read_header(const TomlReader& r, Scenario& s) {
  s.name = r.string("scenario.name").value_or(std::filesystem::path(s.file).stem().string());
  s.description = r.string("scenario.description").value_or("");
  s.plant = r.string("scenario.plant", true).value();
  if (auto p = r.string("scenario.preset")) {
    const std::filesystem::path preset(*p);
    s.preset =
        preset.is_absolute() ? *p : (std::filesystem::path(s.file).parent_path() / preset).string();
  }
  s.duration_s = r.number("scenario.duration_s", Range::left_open(0, 1e6), true);
  s.plant_rate_hz = r.number("scenario.plant_rate_hz", Range::closed(10, 100000));
  s.initial_angle_deg = r.number("scenario.initial_angle_deg", Range::closed(-180, 180));
  s.trace_period_s = r.number("scenario.trace_period_s", Range::left_open(0, 100));
  s.seed = static_cast<uint64_t>(r.integer("scenario.seed", Range::closed(0, 9.0e15)).value_or(1));
  s.dut_cmd = r.string("dut.cmd");
  s.link = r.string("dut.link");
  s.device = r.string("dut.device");
  s.can_iface = r.string("dut.can_iface");
}

}  // namespace

Scenario load_scenario(const std::string& file) {
  const toml::table root = rt::config::parse_file(file);
  const TomlReader r(file, root);
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key == "scenario" || key == "dut") {
      if (!node.is_table()) r.fail(key, &node, "wrong type", "table [" + key + "]");
      continue;
    }
    if (key == "event" || key == "criterion") continue;
    r.fail(key, nullptr, "unknown section", "[scenario], [dut], [[event]], [[criterion]]");
  }
  static constexpr std::array<std::string_view, 9> kScenarioKeys = {
      "name",          "description",       "plant", "preset",        "duration_s",
      "plant_rate_hz", "initial_angle_deg", "seed",  "trace_period_s"};
  static constexpr std::array<std::string_view, 4> kDutKeys = {"cmd", "link", "device",
                                                               "can_iface"};
  if (const auto* t = r.section("scenario"))
    reject_unknown_keys(r, *t, "scenario", {kScenarioKeys.begin(), kScenarioKeys.end()});
  if (const auto* t = r.section("dut"))
    reject_unknown_keys(r, *t, "dut", {kDutKeys.begin(), kDutKeys.end()});
  Scenario s;
  s.file = file;
  read_header(r, s);
  const std::size_t events = array_size(r, "event");
  if (events > FaultTimeline::kMaxEvents) {
    r.fail("event", nullptr, fmt::format("{} events", events),
           fmt::format("at most {}", FaultTimeline::kMaxEvents));
  }
  for (std::size_t i = 0; i < events; ++i) s.events.push_back(read_event(r, i, *s.duration_s));
  const std::size_t criteria = array_size(r, "criterion");
  if (criteria > CriteriaTracker::kMax) {
    r.fail("criterion", nullptr, fmt::format("{} criteria", criteria),
           fmt::format("at most {}", CriteriaTracker::kMax));
  }
  for (std::size_t i = 0; i < criteria; ++i) {
    s.criteria.push_back(read_criterion(r, i, *s.duration_s));
    for (std::size_t j = 0; j < i; ++j) {
      if (s.criteria[j].name == s.criteria[i].name)
        r.fail(fmt::format("criterion[{}].name", i), nullptr,
               "the name \"" + s.criteria[i].name + "\" is taken by criterion[" +
                   std::to_string(j) + "]",
               "a name unique in the scenario");
    }
  }
  return s;
}

namespace {
// A parameter change names one of the plant's parameters and stays in that parameter's range.
void check_parameter(const Scenario& s, const ScenarioEvent& e, const PlantPorts& ports,
                     FaultEvent* f) {
  const auto it = std::find_if(ports.parameters.begin(), ports.parameters.end(),
                               [&](const plant::ParameterPort& p) { return p.name == e.channel; });
  if (it == ports.parameters.end()) {
    std::string list;
    for (const auto& p : ports.parameters) list += (list.empty() ? "" : ", ") + std::string(p.name);
    throw rt::ConfigError(rt::ConfigDiagnostic{
        .file = s.file,
        .key = e.key + ".channel",
        .value = "\"" + e.channel + "\"",
        .problem = "no parameter of that name on plant " + s.plant,
        .allowed = list.empty() ? "none (this plant has no parameter a scenario may change)" : list,
        .expected = "",
        .range = ""});
  }
  const Range range = Range::closed(it->min, it->max);
  if (!range.contains(*e.value)) {
    throw rt::ConfigError(rt::ConfigDiagnostic{.file = s.file,
                                               .key = e.key + ".value",
                                               .value = rt::config::format_number(*e.value),
                                               .problem = "out of range for " + e.channel,
                                               .allowed = range.text(),
                                               .expected = "number",
                                               .range = range.text()});
  }
  f->channel = static_cast<int>(it - ports.parameters.begin());
}
}  // namespace

std::vector<FaultEvent> compile_events(const Scenario& s, const PlantPorts& ports,
                                       double plant_step_s, bool byte_stream_link) {
  std::vector<FaultEvent> out;
  const toml::table empty;
  const TomlReader r(s.file, empty);
  for (const ScenarioEvent& e : s.events) {
    FaultEvent f;
    f.kind = e.kind;
    f.start_step = std::llround(e.at_s / plant_step_s);
    if (e.duration_s > 0)
      f.end_step = f.start_step + std::max<int64_t>(1, std::llround(e.duration_s / plant_step_s));
    f.has_value = e.value.has_value();
    f.value = e.value.value_or(0);
    f.count = e.count;
    f.of = e.of;
    f.delay_ns = std::llround(e.delay_ms * 1e6);
    f.direction = e.direction;
    f.hang_up = e.hang_up;
    if (e.kind == FaultKind::kDutyPrbs) {
      f.count = static_cast<uint32_t>(std::max<int64_t>(1, std::llround(e.hold_s / plant_step_s)));
    }
    const auto find = [&](const std::vector<std::string>& names, const char* what) {
      const auto it = std::find(names.begin(), names.end(), e.channel);
      if (it == names.end()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        r.fail(e.key + ".channel", nullptr,
               fmt::format("no {} channel \"{}\" on plant {}", what, e.channel, s.plant), list);
      }
      return static_cast<int>(it - names.begin());
    };
    if (is_sensor_fault(e.kind)) f.channel = find(ports.sensors, "sensor");
    if (is_actuator_fault(e.kind))
      f.channel = e.channel.empty() ? -1 : find(ports.actuators, "actuator");
    if (is_load_event(e.kind)) f.channel = find(ports.loads, "load");
    if (e.kind == FaultKind::kParameterChange) check_parameter(s, e, ports, &f);
    if (e.kind == FaultKind::kLoadImpulse) {
      const double spread_s = e.duration_s > 0 ? e.duration_s : kDefaultImpulseDurationS;
      f.end_step = f.start_step + std::max<int64_t>(1, std::llround(spread_s / plant_step_s));
      // The impulse the plant receives is the one asked for: over the whole steps it spans.
      f.value = *e.value / (static_cast<double>(f.end_step - f.start_step) * plant_step_s);
    }
    const bool bytes = e.kind == FaultKind::kLinkCorrupt || e.kind == FaultKind::kLinkGarbage;
    if (bytes && !byte_stream_link) {
      r.fail(e.key + ".kind", nullptr,
             std::string(to_string(e.kind)) +
                 " needs a serial link (a CAN controller drops a frame with a bad CRC itself: "
                 "use link_drop)",
             "a serial or pty link");
    }
    out.push_back(f);
  }
  return out;
}

void resolve_criteria(Scenario& s, const PlantPorts& ports, const std::string& judged_name,
                      const std::string& judged_unit) {
  const toml::table empty;
  const TomlReader r(s.file, empty);
  for (std::size_t i = 0; i < s.criteria.size(); ++i) {
    CriterionSpec& c = s.criteria[i];
    if (!c.quantity.empty()) {
      const auto it = std::find(ports.states.begin(), ports.states.end(), c.quantity);
      if (it == ports.states.end()) {
        std::string list = "\"\" (the judged quantity)";
        for (const auto& n : ports.states) list += ", " + n;
        r.fail(fmt::format("criterion[{}].quantity", i), nullptr,
               "no state \"" + c.quantity + "\" on plant " + s.plant, list);
      }
      c.state_index = static_cast<int>(it - ports.states.begin());
    }
    const std::string q = c.state_index < 0 ? judged_name : c.quantity;
    const std::string u = criterion_unit(c, judged_unit);
    switch (c.kind) {
      case CriterionKind::kSettle:
        c.description =
            fmt::format("|{}| <= {:.4g} {} from t={:.3f} s to the end", q, c.limit, u, c.from_s);
        break;
      case CriterionKind::kBound:
        c.description = c.from_s > 0 ? fmt::format("|{}| <= {:.4g} {} from t={:.3f} s on", q,
                                                   c.limit, u, c.from_s)
                                     : fmt::format("|{}| <= {:.4g} {} at all times", q, c.limit, u);
        break;
      case CriterionKind::kEndState:
        c.description = fmt::format("|{}| <= {:.4g} {} at the end", q, c.limit, u);
        break;
      case CriterionKind::kMustFall:
        c.description =
            fmt::format("|{}| reaches {:.4g} {} (the plant must be lost)", q, c.limit, u);
        break;
      case CriterionKind::kMustTrip:
        c.description = fmt::format("every duty off for the last {:.3f} s", c.hold_s);
        break;
      case CriterionKind::kDutLatency:
        c.description = fmt::format("DUT response p99 <= {:.3f} ms", c.limit);
        break;
      case CriterionKind::kDutPeriod:
        c.description =
            fmt::format("DUT period p1..p99 within {:.3f} +- {:.3f} ms", c.nominal_ms, c.limit);
        break;
      case CriterionKind::kFrameLoss:
        c.description = fmt::format("actuator frames lost <= {:.4g}", c.limit);
        break;
      case CriterionKind::kLinkErrors:
        c.description = fmt::format("undecodable frames from the DUT <= {:.0f}", c.limit);
        break;
      case CriterionKind::kOverruns:
        c.description = fmt::format("loop overruns <= {:.0f}", c.limit);
        break;
      case CriterionKind::kCount:
        break;
    }
  }
}

std::vector<CriterionSpec> default_criteria(double duration_s, double threshold) {
  CriterionSpec c;
  c.kind = CriterionKind::kSettle;
  c.name = "balanced";
  c.limit = threshold;
  c.from_s = duration_s / 2;
  return {c};
}

}  // namespace hil::rig
