// Strict loading of the deadline-check configuration (docs/monitor.md, "Checks configuration").
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "hil/monitor/deadline_checks.hpp"

namespace hil::monitor {

namespace {

struct NumberRange {
  double lo, hi;
  bool lo_open;
  std::string text() const { return fmt::format("{}{}, {}]", lo_open ? "(" : "[", lo, hi); }
  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  }
};

// The accepted sections and keys.
const std::map<std::string, std::set<std::string>, std::less<>>& schema() {
  static const std::map<std::string, std::set<std::string>, std::less<>> s{
      {"checks", {"grace_s"}},
      {"loop", {"enabled", "max_overruns_per_s"}},
      {"dut_response", {"enabled", "statistic", "deadline_ms"}},
      {"dut_period", {"enabled", "expected_ms", "tolerance_ms", "max_jitter_ms"}},
      {"frame_loss", {"enabled", "max_ratio", "min_frames"}},
  };
  return s;
}

std::string join(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    default:
      return "date/time";
  }
}

std::string value_text(const toml::node& n) {
  if (const auto* s = n.as_string()) return fmt::format("\"{}\"", s->get());
  if (const auto* i = n.as_integer()) return fmt::format("{}", i->get());
  if (const auto* f = n.as_floating_point()) return fmt::format("{}", f->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  return "<" + type_name(n) + ">";
}

std::string wrong_type(const toml::node& n) {
  return "wrong type (" + type_name(n) + ")";
}

class Loader {
 public:
  Loader(std::string file, const toml::table& root) : file_(std::move(file)), root_(root) {}

  [[noreturn]] void fail(std::string_view key, const toml::node* n, std::string_view problem,
                         std::string_view allowed) const {
    throw std::runtime_error(fmt::format("{}: {}{}: {}; allowed {}", file_, key,
                                         n != nullptr ? " = " + value_text(*n) : std::string(),
                                         problem, allowed));
  }

  const toml::table* section(std::string_view name) const { return root_[name].as_table(); }

  std::optional<double> number(std::string_view sec, std::string_view key, NumberRange range,
                               bool required) const {
    const std::string path = fmt::format("{}.{}", sec, key);
    const toml::node* n = root_.at_path(path).node();
    if (n == nullptr) {
      if (required) fail(path, nullptr, "missing required key", range.text());
      return std::nullopt;
    }
    double v = 0;
    if (const auto* i = n->as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = n->as_floating_point()) {
      v = f->get();
    } else {
      fail(path, n, wrong_type(*n), "number in " + range.text());
    }
    if (!range.contains(v)) fail(path, n, "out of range", range.text());
    return v;
  }

  std::optional<uint64_t> integer(std::string_view sec, std::string_view key, int64_t lo,
                                  int64_t hi, bool required) const {
    const std::string path = fmt::format("{}.{}", sec, key);
    const std::string allowed = fmt::format("integer in [{}, {}]", lo, hi);
    const toml::node* n = root_.at_path(path).node();
    if (n == nullptr) {
      if (required) fail(path, nullptr, "missing required key", allowed);
      return std::nullopt;
    }
    const auto* i = n->as_integer();
    if (i == nullptr) fail(path, n, wrong_type(*n), allowed);
    if (i->get() < lo || i->get() > hi) fail(path, n, "out of range", allowed);
    return static_cast<uint64_t>(i->get());
  }

  bool enabled(std::string_view sec) const {
    const std::string path = fmt::format("{}.enabled", sec);
    const toml::node* n = root_.at_path(path).node();
    if (n == nullptr) return true;
    const auto* b = n->as_boolean();
    if (b == nullptr) fail(path, n, wrong_type(*n), "true | false");
    return b->get();
  }

  std::string choice(std::string_view sec, std::string_view key, const std::set<std::string>& ok,
                     std::string fallback) const {
    const std::string path = fmt::format("{}.{}", sec, key);
    std::string allowed;
    for (const auto& c : ok) allowed += (allowed.empty() ? "\"" : " | \"") + c + "\"";
    const toml::node* n = root_.at_path(path).node();
    if (n == nullptr) return fallback;
    const auto* s = n->as_string();
    if (s == nullptr) fail(path, n, wrong_type(*n), allowed);
    if (ok.count(s->get()) == 0) fail(path, n, "not an allowed value", allowed);
    return s->get();
  }

  void check_names() const {
    std::set<std::string> sections;
    for (const auto& [name, _] : schema()) sections.insert(name);
    for (const auto& [k, node] : root_) {
      const std::string name(k.str());
      const auto it = schema().find(name);
      if (it == schema().end()) {
        fail(name, nullptr, "unknown section", "sections: " + join(sections));
      }
      const auto* table = node.as_table();
      if (table == nullptr)
        fail(name, &node, "not a table", "[" + name + "] with keys " + join(it->second));
      for (const auto& [key, value] : *table) {
        if (it->second.count(std::string(key.str())) == 0) {
          fail(fmt::format("{}.{}", name, key.str()), nullptr, "unknown key",
               fmt::format("keys in [{}]: {}", name, join(it->second)));
        }
      }
    }
  }

 private:
  std::string file_;
  const toml::table& root_;
};

constexpr NumberRange kMs{0, 10000, true};
constexpr NumberRange kMsOrZero{0, 10000, false};

}  // namespace

ChecksConfig load_checks_config(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw std::runtime_error(fmt::format("{}: line {}, column {}: TOML syntax error: {}", path,
                                         where.line, where.column, e.description()));
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot read: {}", path, e.what()));
  }
  const Loader l(path, root);
  l.check_names();
  ChecksConfig c;
  c.file = path;
  if (const auto g = l.number("checks", "grace_s", {0, 3600, false}, false)) c.grace_s = *g;
  if (l.section("loop") != nullptr && l.enabled("loop")) {
    c.max_overruns_per_s = l.integer("loop", "max_overruns_per_s", 0, 100'000'000, true);
  }
  if (l.section("dut_response") != nullptr && l.enabled("dut_response")) {
    ChecksConfig::DutResponse r;
    r.statistic = l.choice("dut_response", "statistic", {"p50", "p99", "max"}, "p99");
    r.deadline_ms = *l.number("dut_response", "deadline_ms", kMs, true);
    c.dut_response = r;
  }
  if (l.section("dut_period") != nullptr && l.enabled("dut_period")) {
    ChecksConfig::DutPeriod p;
    p.expected_ms = *l.number("dut_period", "expected_ms", kMs, true);
    p.tolerance_ms = l.number("dut_period", "tolerance_ms", kMsOrZero, false);
    p.max_jitter_ms = l.number("dut_period", "max_jitter_ms", kMsOrZero, false);
    if (!p.tolerance_ms && !p.max_jitter_ms) {
      l.fail("dut_period", nullptr, "nothing to check",
             "tolerance_ms and/or max_jitter_ms in [0, 10000]");
    }
    c.dut_period = p;
  }
  if (l.section("frame_loss") != nullptr && l.enabled("frame_loss")) {
    ChecksConfig::FrameLoss f;
    f.max_ratio = *l.number("frame_loss", "max_ratio", {0, 1, false}, true);
    if (const auto m = l.integer("frame_loss", "min_frames", 1, 1'000'000'000, false)) {
      f.min_frames = *m;
    }
    c.frame_loss = f;
  }
  return c;
}

}  // namespace hil::monitor
