#include "hil/soak/soak_record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <tuple>

namespace hil::soak {
namespace fs = std::filesystem;
namespace {

constexpr std::string_view kHzSeq = " Hz seq ";

// At most 40 characters of a field's text, for an error message.
std::string excerpt(std::string_view s) {
  return s.size() > 40 ? std::string(s.substr(0, 40)) + "..." : std::string(s);
}

// The whole of `s` as a finite number (no leading blanks, no trailing text), or nullopt.
std::optional<double> to_number(std::string_view s) {
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

double number_field(std::string_view text, const std::string& field) {
  if (const auto v = to_number(text)) return *v;
  throw SoakFieldError(field, "not a number: '" + excerpt(text) + "'");
}

// s.substr(pos, n) that is empty instead of throwing when pos is past the end.
std::string_view slice(std::string_view s, std::size_t pos, std::size_t n) {
  return pos > s.size() ? std::string_view() : s.substr(pos, n);
}

// The text from `pos` up to the next space or the end.
std::string_view token_at(std::string_view s, std::size_t pos) {
  if (pos >= s.size()) return {};
  const std::size_t end = s.find(' ', pos);
  return s.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
}

// The token after the first `label` at or after `from`; nullopt if the label is absent.
std::optional<std::string_view> after_label(std::string_view line, std::string_view label,
                                            std::size_t from) {
  const std::size_t at = line.find(label, from);
  if (at == std::string_view::npos) return std::nullopt;
  return token_at(line, at + label.size());
}

// Calls fn(line) for each line of `p` (none if it cannot be opened); a SoakFieldError becomes a
// std::runtime_error "FILE:LINE: FIELD: ...". fn returns false to stop.
template <typename Fn>
void for_each_line(const fs::path& p, Fn&& fn) {
  std::ifstream in(p);
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    try {
      if (!fn(line)) return;
    } catch (const SoakFieldError& e) {
      throw std::runtime_error(fmt::format("{}:{}: {}", p.string(), line_no, e.what()));
    }
  }
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

nlohmann::json read_json_if_complete(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return nullptr;  // still running
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(p.string() + ": not valid JSON: " + e.what());
  }
}

void read_resources(const fs::path& p, SoakRecord& r, double until_s) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": cannot open (no resource samples)");
  std::string header;
  std::getline(in, header);
  const auto cols = split(header, ',');
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < cols.size(); ++i) col[cols[i]] = i;
  if (!col.contains("t_s")) throw std::runtime_error(p.string() + ": header has no t_s column");
  const std::vector<std::pair<std::string, std::string>> procs{
      {"rig", "rig"}, {"monitor", "mon"}, {"firmware", "fw"}};
  for (const auto& [name, prefix] : procs) r.processes.push_back({name, {}, {}, {}});
  std::string line;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const auto f = split(line, ',');
    auto field = [&](const std::string& name) -> std::optional<double> {
      const auto it = col.find(name);
      if (it == col.end() || it->second >= f.size() || f[it->second].empty()) return std::nullopt;
      if (const auto v = to_number(f[it->second])) return v;
      throw std::runtime_error(p.string() + ":" + std::to_string(line_no) + ": column " + name +
                               ": not a number: '" + excerpt(f[it->second]) + "'");
    };
    const auto t = field("t_s");
    if (!t) continue;
    if (until_s >= 0 && *t > until_s) break;
    for (std::size_t k = 0; k < procs.size(); ++k) {
      const auto rss = field(procs[k].second + "_rss_kib");
      const auto fds = field(procs[k].second + "_fds");
      // 0 (or a missing field) means the process did not exist at that moment.
      if (!rss || !fds || *rss <= 0) continue;
      r.processes[k].t_s.push_back(*t);
      r.processes[k].rss_kib.push_back(*rss);
      r.processes[k].fds.push_back(*fds);
    }
    if (const auto l = field("load1")) {
      r.load1_t_s.push_back(*t);
      r.load1.push_back(*l);
    }
    r.duration_s = std::max(r.duration_s, *t);
  }
}

}  // namespace

bool parse_monitor_line(const std::string& line_text, std::string& rig, MonitorSecond& out) {
  const std::string_view line(line_text);
  // Head: "[RIG] RATE Hz seq "; anything else is not a monitor line.
  if (line.empty() || line[0] != '[') return false;
  const std::size_t close = line.find(']', 1);
  if (close == std::string_view::npos || close == 1 || line.substr(close + 1, 1) != " ") {
    return false;
  }
  const std::string_view rate = token_at(line, close + 2);
  const std::size_t head_end = close + 2 + rate.size();
  if (rate.empty() || line.substr(head_end, kHzSeq.size()) != kHzSeq) return false;
  MonitorSecond s;
  s.rate_hz = number_field(rate, "rate (Hz)");
  // Fields are found by their labels, so added fields do not break the parser.
  const std::size_t from = head_end + kHzSeq.size();
  if (const auto gaps = after_label(line, " gaps ", from)) {
    s.gap_events_total = number_field(*gaps, "gaps");
    // " gaps N (M missing)"
    const std::size_t at = static_cast<std::size_t>(gaps->data() - line.data()) + gaps->size();
    const std::string_view rest = line.substr(at);
    const std::string_view missing =
        rest.substr(0, 2) == " (" ? token_at(rest, 2) : std::string_view();
    if (slice(rest, 2 + missing.size(), 9) != " missing)" || missing.empty()) {
      throw SoakFieldError("missing", "expected 'gaps N (M missing)', found '" +
                                          excerpt(line.substr(at - gaps->size())) + "'");
    }
    s.missing_total = number_field(missing, "missing");
  }
  if (const auto w = after_label(line, " wake max ", from)) {
    s.wakeup_max_us = *w == "-" ? -1.0 : number_field(*w, "wake max");
  }
  if (const auto o = after_label(line, " overruns ", from)) {
    s.overruns_total = number_field(*o, "overruns");
  }
  if (const auto f = after_label(line, " frames s/r/bad ", from)) {
    const std::size_t a = f->find('/');
    const std::size_t b = a == std::string_view::npos ? a : f->find('/', a + 1);
    if (b == std::string_view::npos) {
      throw SoakFieldError("frames s/r/bad", "expected 'S/R/BAD', found '" + excerpt(*f) + "'");
    }
    s.frames_sent = number_field(f->substr(0, a), "frames sent");
    s.frames_received = number_field(f->substr(a + 1, b - a - 1), "frames received");
    s.frames_bad = number_field(f->substr(b + 1), "frames bad");
  }
  if (const auto d = after_label(line, " dut lat ", from)) {
    s.dut_latency_us = *d == "-" ? -1.0 : number_field(*d, "dut lat");
  }
  s.dut_alive = line.find(" alive", from) != std::string_view::npos;
  rig.assign(line.substr(1, close - 1));
  out = s;
  return true;
}

std::optional<double> parse_log_time_s(const std::string& line_text) {
  const std::string_view line(line_text);
  // Shape first ("[Y-M-D H:M:S]", Y with an optional sign, S with an optional fraction), then
  // ranges: only a line of that shape is a timestamp, and only then is a bad field an error.
  std::size_t i = 0;
  const auto lit = [&](char c) {
    if (i < line.size() && line[i] == c) {
      ++i;
      return true;
    }
    return false;
  };
  const auto digits = [&](bool sign) -> std::string_view {
    const std::size_t b = i;
    if (sign && i < line.size() && line[i] == '-') ++i;
    const std::size_t d = i;
    while (i < line.size() && i - d < 40 && line[i] >= '0' && line[i] <= '9') ++i;
    return i > d ? line.substr(b, i - b) : std::string_view();
  };
  std::string_view f[5];
  if (!lit('[')) return std::nullopt;
  const char seps[5] = {'-', '-', ' ', ':', ':'};
  for (int k = 0; k < 5; ++k) {
    f[k] = digits(k == 0);
    if (f[k].empty() || !lit(seps[k])) return std::nullopt;
  }
  const std::size_t sec_begin = i;
  while (i < line.size() && i - sec_begin < 40 &&
         (std::isdigit(static_cast<unsigned char>(line[i])) || line[i] == '.'))
    ++i;
  const std::string_view sec = line.substr(sec_begin, i - sec_begin);
  if (sec.empty() || !lit(']')) return std::nullopt;

  struct Field {
    const char* name;
    long long lo, hi;
  };
  constexpr Field kFields[5] = {{"log timestamp year", 1970, 9999},
                                {"log timestamp month", 1, 12},
                                {"log timestamp day", 1, 31},
                                {"log timestamp hour", 0, 23},
                                {"log timestamp minute", 0, 59}};
  long long v[5] = {};
  for (int k = 0; k < 5; ++k) {
    const auto [end, ec] = std::from_chars(f[k].data(), f[k].data() + f[k].size(), v[k]);
    if (ec != std::errc() || end != f[k].data() + f[k].size() || v[k] < kFields[k].lo ||
        v[k] > kFields[k].hi) {
      throw SoakFieldError(kFields[k].name, fmt::format("'{}' is outside {}..{}", excerpt(f[k]),
                                                        kFields[k].lo, kFields[k].hi));
    }
  }
  const auto seconds = to_number(sec);
  if (!seconds || *seconds < 0 || *seconds >= 61) {
    throw SoakFieldError("log timestamp second",
                         "'" + excerpt(sec) + "' is not a number in [0, 61)");
  }
  std::tm tm{};
  tm.tm_year = static_cast<int>(v[0] - 1900);  // in range: 70..8099
  tm.tm_mon = static_cast<int>(v[1] - 1);
  tm.tm_mday = static_cast<int>(v[2]);
  tm.tm_hour = static_cast<int>(v[3]);
  tm.tm_min = static_cast<int>(v[4]);
  return static_cast<double>(timegm(&tm)) + *seconds;
}

std::optional<int> parse_exit_line(const std::string& line_text, const std::string& who) {
  const std::string_view line(line_text);
  const std::string prefix = who + " exit ";
  if (line.substr(0, prefix.size()) != prefix) return std::nullopt;
  const std::string_view n = token_at(line, prefix.size());
  int code = 0;
  const auto [end, ec] = std::from_chars(n.data(), n.data() + n.size(), code);
  if (n.empty() || ec != std::errc() || end != n.data() + n.size()) {
    throw SoakFieldError(who + " exit status", "not an int: '" + excerpt(n) + "'");
  }
  return code;
}

SoakRecord load_soak_record(const std::string& dir, const std::string& rig_name, double until_s) {
  SoakRecord r;
  r.dir = dir;
  r.cut_at_s = until_s;
  const fs::path d(dir);
  if (!fs::is_directory(d)) throw std::runtime_error(dir + ": not a directory");
  read_resources(d / "resources.csv", r, until_s);

  std::string rig = rig_name;
  for_each_line(d / "monitor.txt", [&](const std::string& line) {
    std::string name;
    MonitorSecond s;
    if (!parse_monitor_line(line, name, s)) return true;
    if (rig.empty()) rig = name;
    if (name != rig) return true;
    if (until_s >= 0 && static_cast<double>(r.seconds.size()) >= until_s) return false;
    s.t_s = static_cast<double>(r.seconds.size() + 1);
    r.seconds.push_back(s);
    return true;
  });
  r.duration_s = std::max(r.duration_s, static_cast<double>(r.seconds.size()));

  for (const std::string f : {"rig.txt", "monitor.txt"}) {
    LogVolume v;
    v.file = f;
    std::optional<double> first_log_s;
    std::size_t monitor_lines = 0;
    for_each_line(d / f, [&](const std::string& line) {
      if (until_s >= 0) {
        // Cut the logs at the same point: monitor lines by count, rig lines by their timestamp.
        std::string rig_of_line;
        MonitorSecond unused;
        if (parse_monitor_line(line, rig_of_line, unused) &&
            ++monitor_lines > static_cast<std::size_t>(until_s))
          return false;
        const auto ts = parse_log_time_s(line);
        if (ts && !first_log_s) first_log_s = ts;
        if (ts && *ts - *first_log_s > until_s) return false;
        if (!ts && f == "rig.txt" && first_log_s) return true;  // the final report
      }
      // The runner's own "... exit N" bookkeeping lines are not part of the logs.
      if (line.rfind("rig exit ", 0) == 0 || line.rfind("monitor exit ", 0) == 0) return true;
      v.bytes += static_cast<double>(line.size() + 1);
      v.lines += 1;
      if (line.find("event dut_silent") != std::string::npos && f == "rig.txt") {
        r.dut_silent_events += 1;
      }
      return true;
    });
    r.logs.push_back(v);
  }
  // The last exit line of each file (the whole file, also with until_s).
  for (const auto& [file, who, code] : {std::tuple{"rig.txt", "rig", &r.rig_exit},
                                        std::tuple{"monitor.txt", "monitor", &r.monitor_exit}}) {
    for_each_line(d / file, [&, who = who, code = code](const std::string& line) {
      if (const auto c = parse_exit_line(line, who)) *code = c;
      return true;
    });
  }
  r.rig_report = read_json_if_complete(d / "rig.json");
  r.monitor_report =
      until_s >= 0 ? nlohmann::json(nullptr) : read_json_if_complete(d / "monitor.json");
  r.run_info = read_json_if_complete(d / "run.json");
  return r;
}

}  // namespace hil::soak
