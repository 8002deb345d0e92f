#include "hil/soak/soak_config.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <set>

namespace hil::soak {
namespace {

struct Reader {
  const std::string& path;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw SoakConfigError(fmt::format("{}: key '{}': {}", path, key, what));
  }

  void only_keys(const toml::table& t, const std::string& section,
                 const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (!allowed.contains(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(section + "." + key, "unknown key (allowed in [" + section + "]: " + list + ")");
      }
    }
  }

  std::optional<double> number(const toml::table& t, const std::string& section,
                               const std::string& key, double lo, double hi) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return std::nullopt;
    std::optional<double> v = n->value<double>();  // integers convert too
    const std::string full = section + "." + key;
    const std::string range = fmt::format("a number in [{}, {}]", lo, hi);
    if (!v || !n->is_number()) fail(full, "must be " + range);
    if (!(*v >= lo && *v <= hi))
      fail(full, fmt::format("{} is out of range: must be {}", *v, range));
    return v;
  }

  std::optional<std::string> string(const toml::table& t, const std::string& section,
                                    const std::string& key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return std::nullopt;
    if (!n->is_string()) fail(section + "." + key, "must be a string");
    return n->value<std::string>();
  }

  std::vector<std::string> strings(const toml::table& t, const std::string& section,
                                   const std::string& key) const {
    std::vector<std::string> out;
    const toml::node* n = t.get(key);
    if (n == nullptr) return out;
    const toml::array* a = n->as_array();
    if (a == nullptr) fail(section + "." + key, "must be an array of strings");
    for (const auto& e : *a) {
      if (!e.is_string()) fail(section + "." + key, "must be an array of strings");
      out.push_back(*e.value<std::string>());
    }
    return out;
  }

  const toml::table* table(const toml::table& root, const std::string& name) const {
    const toml::node* n = root.get(name);
    if (n == nullptr) return nullptr;
    if (!n->is_table()) fail(name, "must be a table [" + name + "]");
    return n->as_table();
  }
};

}  // namespace

SoakConfig load_soak_config(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw SoakConfigError(
        fmt::format("{}: line {}: {}", path, e.source().begin.line, std::string(e.description())));
  }
  SoakConfig c;
  c.path = path;
  const Reader r{path};
  r.only_keys(root, "", {"run", "analysis", "thresholds"});

  if (const toml::table* t = r.table(root, "run")) {
    r.only_keys(
        *t, "run",
        {"duration_s", "sample_interval_s", "dds_config", "dut_cmd", "rig_args", "monitor_args"});
    c.run.duration_s = r.number(*t, "run", "duration_s", 10, 1e7).value_or(c.run.duration_s);
    c.run.sample_interval_s =
        r.number(*t, "run", "sample_interval_s", 1, 3600).value_or(c.run.sample_interval_s);
    c.run.dds_config = r.string(*t, "run", "dds_config").value_or("");
    c.run.dut_cmd = r.string(*t, "run", "dut_cmd").value_or("");
    c.run.rig_args = r.strings(*t, "run", "rig_args");
    c.run.monitor_args = r.strings(*t, "run", "monitor_args");
  }
  if (const toml::table* t = r.table(root, "analysis")) {
    r.only_keys(*t, "analysis",
                {"warmup_s", "interval_s", "journal_overhead_bytes_per_line", "title", "note"});
    auto& a = c.analysis;
    a.warmup_s = r.number(*t, "analysis", "warmup_s", 0, 1e7).value_or(a.warmup_s);
    a.interval_s = r.number(*t, "analysis", "interval_s", 1, 1e7).value_or(a.interval_s);
    a.journal_overhead_bytes_per_line =
        r.number(*t, "analysis", "journal_overhead_bytes_per_line", 0, 1e5)
            .value_or(a.journal_overhead_bytes_per_line);
    a.title = r.string(*t, "analysis", "title").value_or(a.title);
    a.note = r.string(*t, "analysis", "note").value_or(a.note);
  }
  if (const toml::table* t = r.table(root, "thresholds")) {
    r.only_keys(*t, "thresholds",
                {"rss_slope_kib_per_h_max", "rss_growth_kib_max", "fd_growth_max",
                 "overrun_fraction_max", "wakeup_max_us_max", "telemetry_missing_max",
                 "telemetry_queue_drops_max", "link_bad_frames_max", "dut_alive_fraction_min",
                 "dut_latency_p99_us_max", "log_bytes_per_h_max", "require_clean_exit"});
    auto& h = c.thresholds;
    const std::string s = "thresholds";
    h.rss_slope_kib_per_h_max = r.number(*t, s, "rss_slope_kib_per_h_max", 0, 1e9);
    h.rss_growth_kib_max = r.number(*t, s, "rss_growth_kib_max", 0, 1e9);
    h.fd_growth_max = r.number(*t, s, "fd_growth_max", 0, 1e6);
    h.overrun_fraction_max = r.number(*t, s, "overrun_fraction_max", 0, 1);
    h.wakeup_max_us_max = r.number(*t, s, "wakeup_max_us_max", 0, 1e9);
    h.telemetry_missing_max = r.number(*t, s, "telemetry_missing_max", 0, 1e12);
    h.telemetry_queue_drops_max = r.number(*t, s, "telemetry_queue_drops_max", 0, 1e12);
    h.link_bad_frames_max = r.number(*t, s, "link_bad_frames_max", 0, 1e12);
    h.dut_alive_fraction_min = r.number(*t, s, "dut_alive_fraction_min", 0, 1);
    h.dut_latency_p99_us_max = r.number(*t, s, "dut_latency_p99_us_max", 0, 1e9);
    h.log_bytes_per_h_max = r.number(*t, s, "log_bytes_per_h_max", 0, 1e15);
    if (const toml::node* n = t->get("require_clean_exit")) {
      if (!n->is_boolean()) r.fail("thresholds.require_clean_exit", "must be true or false");
      h.require_clean_exit = *n->value<bool>();
    }
  }
  return c;
}

}  // namespace hil::soak
