// Strict loading of the deadline-check configuration (docs/monitor.md, "Checks configuration").
#include <string>
#include <string_view>

#include "hil/monitor/deadline_checks.hpp"
#include "hil/rt/toml_config.hpp"

namespace hil::monitor {

namespace {

using hil::rt::config::Range;
using hil::rt::config::SectionKeys;
using hil::rt::config::TomlReader;

// The accepted sections and keys (keys alphabetical, as the error message lists them).
constexpr std::string_view kChecksKeys[] = {"grace_s"};
constexpr std::string_view kLoopKeys[] = {"enabled", "max_overruns_per_s"};
constexpr std::string_view kDutResponseKeys[] = {"deadline_ms", "enabled", "statistic"};
constexpr std::string_view kDutPeriodKeys[] = {"enabled", "expected_ms", "max_jitter_ms",
                                               "tolerance_ms"};
constexpr std::string_view kFrameLossKeys[] = {"enabled", "max_ratio", "min_frames"};
constexpr SectionKeys kSchema[] = {{"checks", kChecksKeys},
                                   {"loop", kLoopKeys},
                                   {"dut_response", kDutResponseKeys},
                                   {"dut_period", kDutPeriodKeys},
                                   {"frame_loss", kFrameLossKeys}};
constexpr std::string_view kStatistics[] = {"p50", "p99", "max"};

constexpr Range kMs = Range::left_open(0, 10000);
constexpr Range kMsOrZero = Range::closed(0, 10000);

// A section that is present and not switched off with enabled = false.
bool enabled(const TomlReader& r, std::string_view section) {
  return r.section(section) != nullptr &&
         r.boolean(std::string(section) + ".enabled").value_or(true);
}

}  // namespace

ChecksConfig load_checks_config(const std::string& path) {
  const toml::table root = hil::rt::config::parse_file(path);
  const TomlReader r(path, root);
  r.reject_unknown(kSchema);
  ChecksConfig c;
  c.file = path;
  if (const auto g = r.number("checks.grace_s", Range::closed(0, 3600))) c.grace_s = *g;
  if (enabled(r, "loop")) {
    const auto n = r.integer("loop.max_overruns_per_s", Range::closed(0, 1e8), true);
    c.max_overruns_per_s = static_cast<uint64_t>(*n);
  }
  if (enabled(r, "dut_response")) {
    ChecksConfig::DutResponse d;
    d.statistic = kStatistics[r.choice("dut_response.statistic", kStatistics).value_or(1)];
    d.deadline_ms = *r.number("dut_response.deadline_ms", kMs, true);
    c.dut_response = d;
  }
  if (enabled(r, "dut_period")) {
    ChecksConfig::DutPeriod p;
    p.expected_ms = *r.number("dut_period.expected_ms", kMs, true);
    p.tolerance_ms = r.number("dut_period.tolerance_ms", kMsOrZero);
    p.max_jitter_ms = r.number("dut_period.max_jitter_ms", kMsOrZero);
    if (!p.tolerance_ms && !p.max_jitter_ms) {
      r.fail("dut_period", nullptr, "nothing to check",
             "tolerance_ms and/or max_jitter_ms in " + kMsOrZero.text());
    }
    c.dut_period = p;
  }
  if (enabled(r, "frame_loss")) {
    ChecksConfig::FrameLoss f;
    f.max_ratio = *r.number("frame_loss.max_ratio", Range::closed(0, 1), true);
    if (const auto m = r.integer("frame_loss.min_frames", Range::closed(1, 1e9))) {
      f.min_frames = static_cast<uint64_t>(*m);
    }
    c.frame_loss = f;
  }
  return c;
}

}  // namespace hil::monitor
