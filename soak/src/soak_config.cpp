#include "hil/soak/soak_config.hpp"

#include <filesystem>
#include <string_view>

#include "hil/link/make_link.hpp"
#include "hil/link/serial_port.hpp"
#include "hil/rt/toml_config.hpp"

namespace hil::soak {
namespace {

using hil::rt::config::Range;
using hil::rt::config::SectionKeys;
using hil::rt::config::TomlReader;

// The accepted keys of each section (alphabetical, as the error message lists them).
constexpr std::string_view kRunKeys[] = {
    "baud",    "can_iface", "dds_config",   "device",   "duration_s",
    "dut_cmd", "link",      "monitor_args", "rig_args", "sample_interval_s"};
constexpr std::string_view kAnalysisKeys[] = {"interval_s", "journal_overhead_bytes_per_line",
                                              "note", "title", "warmup_s"};
constexpr std::string_view kThresholdKeys[] = {
    "dut_alive_fraction_min", "dut_latency_p99_us_max",    "fd_growth_max",
    "link_bad_frames_max",    "log_bytes_per_h_max",       "overrun_fraction_max",
    "require_clean_exit",     "rss_growth_kib_max",        "rss_slope_kib_per_h_max",
    "telemetry_missing_max",  "telemetry_queue_drops_max", "wakeup_max_us_max"};
constexpr SectionKeys kSchema[] = {
    {"run", kRunKeys}, {"analysis", kAnalysisKeys}, {"thresholds", kThresholdKeys}};

// Every "{configdir}" in `s` replaced by `dir`.
std::string expand_configdir(std::string s, const std::string& dir) {
  constexpr std::string_view kToken = "{configdir}";
  for (std::size_t at = s.find(kToken); at != std::string::npos; at = s.find(kToken, at)) {
    s.replace(at, kToken.size(), dir);
    at += dir.size();
  }
  return s;
}

// Paths in a soak configuration are relative to the directory of the file (never to the working
// directory of hil-soak): a relative run.dds_config is resolved against it, and "{configdir}" in
// rig_args, monitor_args and dut_cmd expands to it.
void resolve_paths(const std::string& path, SoakRunConfig& run) {
  namespace fs = std::filesystem;
  const std::string dir = fs::absolute(fs::path(path)).parent_path().lexically_normal().string();
  if (!run.dds_config.empty()) {
    fs::path p(expand_configdir(run.dds_config, dir));
    if (p.is_relative()) p = fs::path(dir) / p;
    run.dds_config = p.lexically_normal().string();
    // The error_code overload: a name too long for the file system (ENAMETOOLONG) or an
    // unreadable directory is a bad value of this key, not a std::filesystem_error.
    std::error_code ec;
    const fs::file_status st = fs::status(run.dds_config, ec);
    if (!fs::is_regular_file(st)) {
      const std::string why = ec && ec != std::errc::no_such_file_or_directory
                                  ? ec.message()
                                  : (fs::exists(st) ? "not a regular file" : "no such file");
      throw SoakConfigError(path, "run.dds_config",
                            path + ": run.dds_config: " + why + ": " + run.dds_config +
                                " (a relative path is relative to the directory of " + path + ")");
    }
  }
  run.dut_cmd = expand_configdir(run.dut_cmd, dir);
  for (auto* args : {&run.rig_args, &run.monitor_args}) {
    for (std::string& a : *args) a = expand_configdir(a, dir);
  }
}

// The link keys, checked here so that a bad one stops hil-soak before it starts anything.
void read_link(const TomlReader& r, SoakRunConfig& run) {
  const auto kinds = link::link_kind_names();
  run.link = std::string(kinds[r.choice("run.link", kinds).value_or(0)]);
  run.device = r.string("run.device").value_or("");
  run.can_iface = r.string("run.can_iface").value_or(run.can_iface);
  if (const auto baud = r.number("run.baud", Range::closed(1, 1e9))) {
    if (!link::SerialPort::is_supported_baud(static_cast<int>(*baud)) ||
        *baud != static_cast<double>(static_cast<int>(*baud))) {
      r.fail("run.baud", r.root().at_path("run.baud").node(), "not a supported rate",
             link::SerialPort::supported_baud_rates_text());
    }
    run.baud = static_cast<int>(*baud);
  }
  if (run.link == "serial" && run.device.empty()) {
    r.fail("run.device", nullptr, "missing (run.link = \"serial\")",
           "the board's tty, e.g. \"/dev/ttyUSB0\"");
  }
}

void read_run(const TomlReader& r, SoakRunConfig& run) {
  run.duration_s = r.number("run.duration_s", Range::closed(10, 1e7)).value_or(run.duration_s);
  run.sample_interval_s =
      r.number("run.sample_interval_s", Range::closed(1, 3600)).value_or(run.sample_interval_s);
  run.dds_config = r.string("run.dds_config").value_or("");
  run.dut_cmd = r.string("run.dut_cmd").value_or("");
  read_link(r, run);
  run.rig_args = r.strings("run.rig_args");
  run.monitor_args = r.strings("run.monitor_args");
}

void read_analysis(const TomlReader& r, SoakAnalysisConfig& a) {
  a.warmup_s = r.number("analysis.warmup_s", Range::closed(0, 1e7)).value_or(a.warmup_s);
  a.interval_s = r.number("analysis.interval_s", Range::closed(1, 1e7)).value_or(a.interval_s);
  a.journal_overhead_bytes_per_line =
      r.number("analysis.journal_overhead_bytes_per_line", Range::closed(0, 1e5))
          .value_or(a.journal_overhead_bytes_per_line);
  a.title = r.string("analysis.title").value_or(a.title);
  a.note = r.string("analysis.note").value_or(a.note);
}

void read_thresholds(const TomlReader& r, SoakThresholds& h) {
  const auto limit = [&](const char* key, double hi) {
    return r.number(std::string("thresholds.") + key, Range::closed(0, hi));
  };
  h.rss_slope_kib_per_h_max = limit("rss_slope_kib_per_h_max", 1e9);
  h.rss_growth_kib_max = limit("rss_growth_kib_max", 1e9);
  h.fd_growth_max = limit("fd_growth_max", 1e6);
  h.overrun_fraction_max = limit("overrun_fraction_max", 1);
  h.wakeup_max_us_max = limit("wakeup_max_us_max", 1e9);
  h.telemetry_missing_max = limit("telemetry_missing_max", 1e12);
  h.telemetry_queue_drops_max = limit("telemetry_queue_drops_max", 1e12);
  h.link_bad_frames_max = limit("link_bad_frames_max", 1e12);
  h.dut_alive_fraction_min = limit("dut_alive_fraction_min", 1);
  h.dut_latency_p99_us_max = limit("dut_latency_p99_us_max", 1e9);
  h.log_bytes_per_h_max = limit("log_bytes_per_h_max", 1e15);
  h.require_clean_exit = r.boolean("thresholds.require_clean_exit").value_or(h.require_clean_exit);
}

}  // namespace

SoakConfig load_soak_config(const std::string& path) {
  const toml::table root = hil::rt::config::parse_file(path);
  const TomlReader r(path, root);
  r.reject_unknown(kSchema);
  SoakConfig c;
  c.path = path;
  read_run(r, c.run);
  resolve_paths(path, c.run);
  read_analysis(r, c.analysis);
  read_thresholds(r, c.thresholds);
  return c;
}

}  // namespace hil::soak
