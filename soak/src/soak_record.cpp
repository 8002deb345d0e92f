#include "hil/soak/soak_record.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

namespace hil::soak {
namespace fs = std::filesystem;
namespace {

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
      try {
        return std::stod(f[it->second]);
      } catch (const std::exception&) {
        throw std::runtime_error(p.string() + ":" + std::to_string(line_no) + ": column " + name +
                                 ": not a number: '" + f[it->second] + "'");
      }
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

std::optional<double> number_after(const std::string& line, const std::regex& re) {
  std::smatch m;
  if (!std::regex_search(line, m, re)) return std::nullopt;
  if (m[1].str() == "-") return -1.0;
  return std::stod(m[1].str());
}

std::optional<int> exit_line(const fs::path& p, const std::string& who) {
  std::ifstream in(p);
  std::string line;
  std::optional<int> code;
  const std::regex re("^" + who + " exit (-?\\d+)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, re)) code = std::stoi(m[1].str());
  }
  return code;
}

}  // namespace

bool parse_monitor_line(const std::string& line, std::string& rig, MonitorSecond& out) {
  // Fields are found by their labels, so added fields do not break the parser.
  static const std::regex head(R"(^\[([^\]]+)\] ([0-9.]+) Hz seq )");
  static const std::regex gaps(R"( gaps (\d+) \((\d+) missing\))");
  static const std::regex wake(R"( wake max (-|[0-9.]+))");
  static const std::regex overruns(R"( overruns (\d+))");
  static const std::regex frames(R"( frames s/r/bad (\d+)/(\d+)/(\d+))");
  static const std::regex dut(R"( dut lat (-|[0-9.]+))");
  std::smatch m;
  if (!std::regex_search(line, m, head)) return false;
  rig = m[1].str();
  out = MonitorSecond{};
  out.rate_hz = std::stod(m[2].str());
  if (std::regex_search(line, m, gaps)) {
    out.gap_events_total = std::stod(m[1].str());
    out.missing_total = std::stod(m[2].str());
  }
  out.wakeup_max_us = number_after(line, wake).value_or(-1);
  out.overruns_total = number_after(line, overruns).value_or(0);
  if (std::regex_search(line, m, frames)) {
    out.frames_sent = std::stod(m[1].str());
    out.frames_received = std::stod(m[2].str());
    out.frames_bad = std::stod(m[3].str());
  }
  out.dut_latency_us = number_after(line, dut).value_or(-1);
  out.dut_alive = line.find(" alive") != std::string::npos;
  return true;
}

namespace {

// Seconds since the epoch of a "[YYYY-MM-DD HH:MM:SS.mmm]" spdlog prefix, or nullopt.
std::optional<double> log_time_s(const std::string& line) {
  std::tm tm{};
  double frac = 0;
  if (line.size() < 25 || line[0] != '[') return std::nullopt;
  if (std::sscanf(line.c_str(), "[%d-%d-%d %d:%d:%lf]", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &frac) != 6) {
    return std::nullopt;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return static_cast<double>(timegm(&tm)) + frac;
}

}  // namespace

SoakRecord load_soak_record(const std::string& dir, const std::string& rig_name, double until_s) {
  SoakRecord r;
  r.dir = dir;
  r.cut_at_s = until_s;
  const fs::path d(dir);
  if (!fs::is_directory(d)) throw std::runtime_error(dir + ": not a directory");
  read_resources(d / "resources.csv", r, until_s);

  std::string rig = rig_name;
  {
    std::ifstream in(d / "monitor.txt");
    std::string line, name;
    MonitorSecond s;
    while (std::getline(in, line)) {
      if (!parse_monitor_line(line, name, s)) continue;
      if (rig.empty()) rig = name;
      if (name != rig) continue;
      if (until_s >= 0 && static_cast<double>(r.seconds.size()) >= until_s) break;
      s.t_s = static_cast<double>(r.seconds.size() + 1);
      r.seconds.push_back(s);
    }
  }
  r.duration_s = std::max(r.duration_s, static_cast<double>(r.seconds.size()));

  for (const char* f : {"rig.txt", "monitor.txt"}) {
    LogVolume v;
    v.file = f;
    std::ifstream in(d / f);
    std::string line;
    std::optional<double> first_log_s;
    std::size_t monitor_lines = 0;
    while (std::getline(in, line)) {
      if (until_s >= 0) {
        // Cut the logs at the same point: monitor lines by count, rig lines by their timestamp.
        std::string rig_of_line;
        MonitorSecond unused;
        if (parse_monitor_line(line, rig_of_line, unused) &&
            ++monitor_lines > static_cast<std::size_t>(until_s))
          break;
        const auto ts = log_time_s(line);
        if (ts && !first_log_s) first_log_s = ts;
        if (ts && *ts - *first_log_s > until_s) break;
        if (!ts && f == std::string("rig.txt") && first_log_s) continue;  // the final report
      }
      // The runner's own "... exit N" bookkeeping lines are not part of the logs.
      if (line.rfind("rig exit ", 0) == 0 || line.rfind("monitor exit ", 0) == 0) continue;
      v.bytes += static_cast<double>(line.size() + 1);
      v.lines += 1;
      if (line.find("event dut_silent") != std::string::npos && f == std::string("rig.txt")) {
        r.dut_silent_events += 1;
      }
    }
    r.logs.push_back(v);
  }
  r.rig_exit = exit_line(d / "rig.txt", "rig");
  r.monitor_exit = exit_line(d / "monitor.txt", "monitor");
  r.rig_report = read_json_if_complete(d / "rig.json");
  r.monitor_report =
      until_s >= 0 ? nlohmann::json(nullptr) : read_json_if_complete(d / "monitor.json");
  r.run_info = read_json_if_complete(d / "run.json");
  return r;
}

}  // namespace hil::soak
