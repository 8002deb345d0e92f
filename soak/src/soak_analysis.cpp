#include "hil/soak/soak_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "hil/rt/exit_codes.hpp"
#include "hil/soak/linear_fit.hpp"

namespace hil::soak {
namespace {

constexpr double kSecondsPerHour = 3600.0;
constexpr double kDefaultLoopRateHz = 10000.0;  // only when no report says otherwise

// Nearest-rank percentile of a copy; NaN for no data.
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// A figure of a check for the verdict's reasons: integers without decimals, else 4 significant.
std::string f_num(const nlohmann::json& v) {
  if (!v.is_number()) return "–";
  const double d = v.get<double>();
  if (std::abs(d - std::round(d)) < 1e-9 && std::abs(d) < 1e15) return fmt::format("{:.0f}", d);
  return fmt::format("{:.4g}", d);
}

// One final report (rig.json, monitor.json) or run.json, read by key: an absent key (or null, as a
// NaN is written) is "not there"; a value of another type than the one expected is an error
// naming the file, the key and the expected type, never silently "not there".
class ReportReader {
 public:
  ReportReader(const nlohmann::json& j, std::string file) : j_(j), file_(std::move(file)) {
    if (!j_.is_null() && !j_.is_object()) fail("", "a JSON object");
  }
  bool present() const { return !j_.is_null(); }

  // The value at `key` ("/loop/cycles"), nullptr when it or a parent is absent or null; a parent
  // that is not an object is an error.
  const nlohmann::json* at(const std::string& key) const {
    const nlohmann::json* cur = &j_;
    if (cur->is_null()) return nullptr;
    std::size_t pos = 1;
    while (pos <= key.size()) {
      const std::size_t slash = std::min(key.find('/', pos), key.size());
      if (!cur->is_object()) fail(key.substr(0, pos - 1), "an object", cur);
      const auto it = cur->find(key.substr(pos, slash - pos));
      if (it == cur->end() || it->is_null()) return nullptr;
      cur = &*it;
      pos = slash + 1;
    }
    return cur;
  }
  std::optional<double> number(const std::string& key) const {
    const nlohmann::json* v = at(key);
    if (v == nullptr) return std::nullopt;
    if (!v->is_number()) fail(key, "a number", v);
    return v->get<double>();
  }
  double number_or(const std::string& key, double fallback) const {
    return number(key).value_or(fallback);
  }
  std::optional<bool> boolean(const std::string& key) const {
    const nlohmann::json* v = at(key);
    if (v == nullptr) return std::nullopt;
    if (!v->is_boolean()) fail(key, "a boolean", v);
    return v->get<bool>();
  }
  std::optional<std::string> string(const std::string& key) const {
    const nlohmann::json* v = at(key);
    if (v == nullptr) return std::nullopt;
    if (!v->is_string()) fail(key, "a string", v);
    return v->get<std::string>();
  }
  const nlohmann::json* object(const std::string& key) const {
    const nlohmann::json* v = at(key);
    if (v != nullptr && !v->is_object()) fail(key, "an object", v);
    return v;
  }
  const nlohmann::json* array(const std::string& key) const {
    const nlohmann::json* v = at(key);
    if (v != nullptr && !v->is_array()) fail(key, "an array", v);
    return v;
  }
  // A reader of a sub-object, for the same file ("/rigs/NAME").
  ReportReader sub(const nlohmann::json& v, const std::string& key) const {
    return ReportReader(v, file_, prefix_ + key);
  }

  [[noreturn]] void fail(const std::string& key, const char* expected,
                         const nlohmann::json* found = nullptr) const {
    const std::string k = prefix_ + key;
    throw std::runtime_error(
        fmt::format("{}: {}expected {}{}", file_, k.empty() ? "" : "key " + k + ": ", expected,
                    found ? fmt::format(", found {} {}", found->type_name(), excerpt(found->dump()))
                          : std::string(", found ") + j_.type_name()));
  }

 private:
  ReportReader(const nlohmann::json& j, std::string file, std::string prefix)
      : j_(j), file_(std::move(file)), prefix_(std::move(prefix)) {
    if (!j_.is_null() && !j_.is_object()) fail("", "an object");
  }
  static std::string excerpt(const std::string& s) {
    return s.size() > 40 ? s.substr(0, 40) + "..." : s;
  }
  const nlohmann::json& j_;
  std::string file_;
  std::string prefix_;
};

nlohmann::json process_trend(const ResourceSeries& s, double warmup_s) {
  std::vector<double> t_h, rss, fds;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    if (s.t_s[i] < warmup_s) continue;
    t_h.push_back(s.t_s[i] / kSecondsPerHour);
    rss.push_back(s.rss_kib[i]);
    fds.push_back(s.fds[i]);
  }
  nlohmann::json j;
  j["name"] = s.name;
  j["samples_total"] = s.t_s.size();
  j["samples_fitted"] = t_h.size();
  if (t_h.empty()) {
    j["fitted"] = false;
    return j;
  }
  const LinearFit rf = fit_line(t_h, rss);
  const LinearFit ff = fit_line(t_h, fds);
  j["fitted"] = t_h.size() >= 2;
  j["fit_from_s"] = t_h.front() * kSecondsPerHour;
  j["fit_to_s"] = t_h.back() * kSecondsPerHour;
  j["rss_first_kib"] = rss.front();
  j["rss_last_kib"] = rss.back();
  j["rss_min_kib"] = *std::min_element(rss.begin(), rss.end());
  j["rss_max_kib"] = *std::max_element(rss.begin(), rss.end());
  j["rss_growth_kib"] = rss.back() - rss.front();
  j["rss_slope_kib_per_h"] = rf.slope;
  // Sustained growth: the lower of the slopes fitted to each half of the window. A leak grows RSS
  // in both halves; a single bounded step (a high-water mark reached once) only in one, so it does
  // not count as a slope (the growth check still sees it).
  double sustained = rf.slope;
  if (t_h.size() >= 8) {
    const auto mid = static_cast<std::ptrdiff_t>(t_h.size() / 2);
    const std::vector<double> t1(t_h.begin(), t_h.begin() + mid),
        r1(rss.begin(), rss.begin() + mid);
    const std::vector<double> t2(t_h.begin() + mid, t_h.end()), r2(rss.begin() + mid, rss.end());
    const double s1 = fit_line(t1, r1).slope, s2 = fit_line(t2, r2).slope;
    j["rss_slope_halves_kib_per_h"] = {s1, s2};
    sustained = std::min(s1, s2);
  }
  j["rss_sustained_slope_kib_per_h"] = sustained;
  j["rss_intercept_kib"] = rf.intercept;
  j["rss_r_squared"] = rf.r_squared;
  j["fds_first"] = fds.front();
  j["fds_last"] = fds.back();
  j["fds_max"] = *std::max_element(fds.begin(), fds.end());
  j["fd_growth"] = *std::max_element(fds.begin(), fds.end()) - fds.front();
  j["fd_slope_per_h"] = ff.slope;
  // Before the warm-up: start-up growth, reported so that it is not mistaken for a leak.
  j["rss_at_start_kib"] = s.rss_kib.empty() ? 0.0 : s.rss_kib.front();
  return j;
}

nlohmann::json intervals(const std::vector<MonitorSecond>& sec, double interval_s) {
  nlohmann::json out = nlohmann::json::array();
  const auto per = static_cast<std::size_t>(std::max(1.0, std::round(interval_s)));
  MonitorSecond before{};
  for (std::size_t start = 0; start < sec.size(); start += per) {
    const std::size_t end = std::min(sec.size(), start + per);
    std::vector<double> wake, dut;
    double rate = 0, dead = 0;
    for (std::size_t i = start; i < end; ++i) {
      if (sec[i].wakeup_max_us >= 0) wake.push_back(sec[i].wakeup_max_us);
      if (sec[i].dut_latency_us >= 0) dut.push_back(sec[i].dut_latency_us);
      rate += sec[i].rate_hz;
      if (!sec[i].dut_alive) dead += 1;
    }
    const MonitorSecond& last = sec[end - 1];
    const double n = static_cast<double>(end - start);
    const double overruns = last.overruns_total - before.overruns_total;
    out.push_back({{"start_s", sec[start].t_s - 1},
                   {"end_s", last.t_s},
                   {"seconds", n},
                   {"rate_hz_mean", rate / n},
                   {"wakeup_max_us_p99", num(percentile(wake, 0.99))},
                   {"wakeup_max_us_max", num(percentile(wake, 1.0))},
                   {"overruns", overruns},
                   {"overruns_per_s", overruns / n},
                   {"telemetry_missing", last.missing_total - before.missing_total},
                   {"frames_bad", last.frames_bad - before.frames_bad},
                   {"dut_latency_us_p99", num(percentile(dut, 0.99))},
                   {"dut_latency_us_max", num(percentile(dut, 1.0))},
                   {"dut_dead_seconds", dead}});
    before = last;
  }
  return out;
}

// The checks and the verdict. A configured check whose figure the record does not have is "not
// judged" (with the reason), never passed: the verdict is then "not judged" unless another check
// failed, and a verdict with no check passed at all is never "pass".
struct Checker {
  nlohmann::json list = nlohmann::json::array();

  void max(const std::string& name, double measured, const std::optional<double>& limit,
           const std::string& unit, const std::string& no_data = kNoData) {
    add(name, measured, limit, unit, true, no_data);
  }
  void min(const std::string& name, double measured, const std::optional<double>& limit,
           const std::string& unit, const std::string& no_data = kNoData) {
    add(name, measured, limit, unit, false, no_data);
  }
  void add(const std::string& name, double measured, const std::optional<double>& limit,
           const std::string& unit, bool is_max, const std::string& no_data) {
    nlohmann::json c{{"name", name},
                     {"measured", num(measured)},
                     {"unit", unit},
                     {"kind", is_max ? "max" : "min"}};
    if (!limit) {
      c["limit"] = nullptr;
      c["result"] = kNotChecked;
    } else if (!std::isfinite(measured)) {
      c["limit"] = *limit;
      c["result"] = kNotJudged;
      c["reason"] = no_data;
    } else {
      c["limit"] = *limit;
      const bool ok = is_max ? measured <= *limit : measured >= *limit;
      c["result"] = ok ? kPass : kFail;
    }
    list.push_back(c);
  }
  // A required condition; unknown (nullopt) is not judged.
  void flag(const std::string& name, std::optional<bool> ok, const std::string& detail,
            const std::string& no_data = kNoData) {
    nlohmann::json c{{"name", name},
                     {"measured", detail},
                     {"unit", ""},
                     {"kind", "condition"},
                     {"limit", "required"}};
    c["result"] = !ok ? kNotJudged : *ok ? kPass : kFail;
    if (!ok) c["reason"] = no_data;
    list.push_back(c);
  }

  static constexpr const char* kPass = "pass";
  static constexpr const char* kFail = "fail";
  static constexpr const char* kNotJudged = "not judged";
  static constexpr const char* kNotChecked = "not checked";
  static inline const std::string kNoData = "no data in the record";
};

double or_nan(const std::optional<double>& v) {
  return v.value_or(std::nan(""));
}

}  // namespace

nlohmann::json analyse_soak(const SoakRecord& rec, const SoakConfig& cfg) {
  const auto& a = cfg.analysis;
  nlohmann::json j;
  const ReportReader rig(rec.rig_report, rec.dir + "/rig.json");
  const ReportReader mon(rec.monitor_report, rec.dir + "/monitor.json");
  const ReportReader info(rec.run_info, rec.dir + "/run.json");
  const bool complete = rig.present();
  j["run"] = {
      {"title", a.title},
      {"note", a.note},
      {"data_dir", rec.dir},
      {"config", cfg.path},
      {"complete", complete},
      {"cut_at_s", rec.cut_at_s >= 0 ? nlohmann::json(rec.cut_at_s) : nlohmann::json(nullptr)},
      {"duration_s", rec.duration_s},
      {"monitor_seconds", rec.seconds.size()},
      {"warmup_s", a.warmup_s},
      {"interval_s", a.interval_s},
      {"rig_exit", rec.rig_exit ? nlohmann::json(*rec.rig_exit) : nlohmann::json(nullptr)},
      {"monitor_exit",
       rec.monitor_exit ? nlohmann::json(*rec.monitor_exit) : nlohmann::json(nullptr)},
      {"info", rec.run_info}};
  if (!rec.load1.empty()) {
    j["run"]["load1_mean"] = [&] {
      double s = 0;
      for (double v : rec.load1) s += v;
      return s / static_cast<double>(rec.load1.size());
    }();
    j["run"]["load1_max"] = *std::max_element(rec.load1.begin(), rec.load1.end());
  }
  // A child of `hil-soak run` that ended before the planned end (run.json "early_exit"; null when
  // none did; absent in a record of an older runner or another script).
  const bool early_exit_known = rec.run_info.is_object() && rec.run_info.contains("early_exit");
  const nlohmann::json* early = info.object("/early_exit");
  std::string early_reason;
  if (early != nullptr) {
    const ReportReader e = info.sub(*early, "/early_exit");
    early_reason = e.string("/reason").value_or("a process exited early");
    nlohmann::json tail = nlohmann::json::array();
    if (const nlohmann::json* t = e.array("/output_tail")) {
      for (const auto& l : *t) {
        if (!l.is_string()) e.fail("/output_tail", "an array of strings", &l);
        tail.push_back(l);
      }
    }
    j["run"]["early_exit"] = {{"process", e.string("/process").value_or("")},
                              {"status", num(or_nan(e.number("/status")))},
                              {"after_s", num(or_nan(e.number("/after_s")))},
                              {"planned_s", num(or_nan(e.number("/planned_s")))},
                              {"reason", early_reason},
                              {"output_file", e.string("/output_file").value_or("")},
                              {"output_tail", tail}};
  }

  // Resources.
  j["processes"] = nlohmann::json::array();
  for (const auto& p : rec.processes) j["processes"].push_back(process_trend(p, a.warmup_s));

  // The processes' own heap figures at exit (hil-rig / hil-monitor --heap-reserve-mib): whether
  // live memory stayed inside the pre-touched reserve, which keeps RSS flat.
  j["heap"] = nlohmann::json::object();
  for (const auto* r : {&rig, &mon}) {
    if (r->object("/heap") != nullptr) {
      nlohmann::json out = nlohmann::json::object();
      for (const char* k : {"reserve_bytes", "heap_bytes", "in_use_bytes"}) {
        out[k] = num(or_nan(r->number(std::string("/heap/") + k)));
      }
      j["heap"][r == &rig ? "rig" : "monitor"] = out;
    }
  }

  // The monitor's first rig (its report is keyed by rig name).
  std::optional<ReportReader> mon_rig;
  bool mon_end_of_run = false;
  if (const nlohmann::json* rigs = mon.object("/rigs")) {
    for (const auto& [name, v] : rigs->items()) {
      const ReportReader one = mon.sub(v, "/rigs/" + name);
      mon_end_of_run = mon_end_of_run || one.boolean("/end_of_run").value_or(false);
      if (!mon_rig) mon_rig.emplace(one);
    }
  }

  // Loop timing.
  const bool have_seconds = !rec.seconds.empty();
  const MonitorSecond last = have_seconds ? rec.seconds.back() : MonitorSecond{};
  std::vector<double> wake_all, dut_all;
  double alive = 0;
  for (const auto& s : rec.seconds) {
    if (s.wakeup_max_us >= 0) wake_all.push_back(s.wakeup_max_us);
    if (s.dut_latency_us >= 0) dut_all.push_back(s.dut_latency_us);
    if (s.dut_alive) alive += 1;
  }
  const double loop_rate = rig.number_or("/rig/loop_rate_hz", kDefaultLoopRateHz);
  std::optional<double> cycles = rig.number("/loop/cycles");
  if (!cycles && mon_rig) cycles = mon_rig->number("/last_sample/cycles_total");
  const bool cycles_estimated = !cycles;
  if (!cycles) cycles = static_cast<double>(rec.seconds.size()) * loop_rate;
  std::optional<double> overruns = rig.number("/loop/overruns");
  if (!overruns && have_seconds) overruns = last.overruns_total;
  // Nothing measured the loop (no rig report, no monitor line): no fraction, not 0.
  const double overrun_fraction =
      overruns && *cycles > 0 ? *overruns / *cycles : (overruns ? 0.0 : std::nan(""));
  j["timing"] = {{"source", complete ? "rig report (every cycle)" : "monitor lines (1-s maxima)"},
                 {"cycles", *cycles},
                 {"cycles_estimated", cycles_estimated},
                 {"overruns", num(or_nan(overruns))},
                 {"overrun_fraction", num(overrun_fraction)},
                 {"skipped_periods", num(or_nan(rig.number("/loop/skipped_periods")))},
                 {"wakeup_p50_us", num(or_nan(rig.number("/loop/wakeup_latency/p50_us")))},
                 {"wakeup_p99_us", num(or_nan(rig.number("/loop/wakeup_latency/p99_us")))},
                 {"wakeup_p999_us", num(or_nan(rig.number("/loop/wakeup_latency/p999_us")))},
                 {"wakeup_max_us",
                  num(rig.number_or("/loop/wakeup_latency/max_us", percentile(wake_all, 1.0)))},
                 {"wakeup_1s_max_p50_us", num(percentile(wake_all, 0.5))},
                 {"wakeup_1s_max_p99_us", num(percentile(wake_all, 0.99))},
                 {"exec_p99_us", num(or_nan(rig.number("/loop/exec_time/p99_us")))},
                 {"exec_max_us", num(or_nan(rig.number("/loop/exec_time/max_us")))}};
  j["intervals"] = intervals(rec.seconds, a.interval_s);

  // Link, DUT, telemetry: the rig's report, else the monitor's last line, else nothing.
  const auto from_rig_or_line = [&](const std::string& key, double line_value) {
    if (const auto v = rig.number(key)) return *v;
    return have_seconds ? line_value : std::nan("");
  };
  const double frames_bad = from_rig_or_line("/link/frames_bad", last.frames_bad);
  j["link"] = {
      {"frames_sent", num(from_rig_or_line("/link/frames_sent", last.frames_sent))},
      {"frames_received", num(from_rig_or_line("/link/frames_received", last.frames_received))},
      {"frames_bad", num(frames_bad)},
      {"crc_errors", num(or_nan(rig.number("/link/crc_errors")))},
      {"tx_dropped", num(or_nan(rig.number("/link/tx_dropped")))},
      {"hangups", num(or_nan(rig.number("/link/hangups")))},
      {"reconnects", num(or_nan(rig.number("/link/reconnects")))}};
  const double seconds = static_cast<double>(rec.seconds.size());
  const double alive_fraction = seconds > 0 ? alive / seconds : std::nan("");
  const double dut_p99 = rig.number_or("/dut_latency/p99_us", percentile(dut_all, 0.99));
  j["dut"] = {
      {"latency_p50_us", num(rig.number_or("/dut_latency/p50_us", percentile(dut_all, 0.5)))},
      {"latency_p99_us", num(dut_p99)},
      {"latency_max_us", num(rig.number_or("/dut_latency/max_us", percentile(dut_all, 1.0)))},
      {"latency_source",
       complete ? "rig report (every answer)" : "monitor lines (last answer each second)"},
      {"alive_fraction", num(alive_fraction)},
      {"silent_events", rec.dut_silent_events},
      {"max_abs_angle_window_deg", num(or_nan(rig.number("/balance/max_abs_angle_window_deg")))}};
  double missing = have_seconds ? last.missing_total : std::nan("");
  double gap_events = have_seconds ? last.gap_events_total : std::nan("");
  if (mon_rig) {
    missing = mon_rig->number_or("/missing_samples", missing);
    gap_events = mon_rig->number_or("/gap_events", gap_events);
  }
  const double queue_drops = or_nan(rig.number("/telemetry/queue_drops"));
  j["telemetry"] = {
      {"gap_events", num(gap_events)},
      {"missing_samples", num(missing)},
      {"queue_drops", num(queue_drops)},
      {"publish_errors", num(or_nan(rig.number("/telemetry/publish_errors")))},
      {"dds_samples_lost", num(or_nan(mon.number("/dds_samples_lost")))},
      {"monitor_end_of_run", mon.present() ? nlohmann::json(mon_end_of_run) : nlohmann::json()}};

  // Logs: what would reach the journal, and the 24 h projection.
  double bytes = 0, lines = 0;
  nlohmann::json files = nlohmann::json::array();
  for (const auto& l : rec.logs) {
    bytes += l.bytes;
    lines += l.lines;
    files.push_back({{"file", l.file}, {"bytes", l.bytes}, {"lines", l.lines}});
  }
  const double hours = rec.duration_s / kSecondsPerHour;
  const double bytes_per_h = hours > 0 ? bytes / hours : std::nan("");
  const double lines_per_h = hours > 0 ? lines / hours : std::nan("");
  j["logs"] = {{"files", files},
               {"bytes", bytes},
               {"lines", lines},
               {"bytes_per_h", num(bytes_per_h)},
               {"lines_per_h", num(lines_per_h)},
               {"text_bytes_24h", num(bytes_per_h * 24)},
               {"journal_overhead_bytes_per_line", a.journal_overhead_bytes_per_line},
               {"journal_bytes_24h_estimate",
                num((bytes_per_h + lines_per_h * a.journal_overhead_bytes_per_line) * 24)}};

  // Checks.
  Checker c;
  const auto& t = cfg.thresholds;
  if (early_exit_known) {
    c.flag("ran to the planned end", early == nullptr,
           early == nullptr ? "yes" : "no: " + early_reason);
  }
  for (const auto& p : j["processes"]) {
    const std::string n = p["name"].get<std::string>();
    const bool fitted = p.value("fitted", false);
    const auto total = p["samples_total"].get<std::size_t>();
    const auto in_fit = p["samples_fitted"].get<std::size_t>();
    const std::string why =
        total == 0 ? "no sample of this process in resources.csv"
        : in_fit == 0
            ? fmt::format("no sample after the {:.0f} s warm-up ({} before it)", a.warmup_s, total)
            : fmt::format("{} sample after the {:.0f} s warm-up (a fit needs 2)", in_fit,
                          a.warmup_s);
    c.max(n + " RSS slope",
          fitted ? p["rss_sustained_slope_kib_per_h"].get<double>() : std::nan(""),
          t.rss_slope_kib_per_h_max, "KiB/h", why);
    c.max(n + " RSS growth after warm-up",
          fitted ? p["rss_growth_kib"].get<double>() : std::nan(""), t.rss_growth_kib_max, "KiB",
          why);
    c.max(n + " fd growth after warm-up", fitted ? p["fd_growth"].get<double>() : std::nan(""),
          t.fd_growth_max, "fds", why);
  }
  const std::string no_loop = "no rig report and no monitor line";
  c.max("overrun fraction", overrun_fraction, t.overrun_fraction_max, "", no_loop);
  c.max("wake-up latency max",
        j["timing"]["wakeup_max_us"].is_null() ? std::nan("")
                                               : j["timing"]["wakeup_max_us"].get<double>(),
        t.wakeup_max_us_max, "us", no_loop);
  c.max("telemetry samples missing", missing, t.telemetry_missing_max, "samples",
        "no monitor report and no monitor line");
  c.max("telemetry queue drops", queue_drops, t.telemetry_queue_drops_max, "samples",
        "no rig report (rig.json empty or absent)");
  c.max("link bad frames", frames_bad, t.link_bad_frames_max, "frames", no_loop);
  c.min("DUT alive fraction", alive_fraction, t.dut_alive_fraction_min, "", "no monitor line");
  c.max("DUT latency p99", dut_p99, t.dut_latency_p99_us_max, "us",
        "no DUT answer in the rig report or the monitor lines");
  c.max("log volume", bytes_per_h, t.log_bytes_per_h_max, "bytes/h", "the record covers no time");
  if (t.require_clean_exit) {
    c.flag("run complete (rig.json written)", complete, complete ? "yes" : "no (partial record)");
    const bool rig_ok = rec.rig_exit && *rec.rig_exit == 0;
    c.flag("rig exit status 0", rig_ok, rec.rig_exit ? std::to_string(*rec.rig_exit) : "unknown");
    const bool mon_ok = rec.monitor_exit && *rec.monitor_exit == 0;
    c.flag("monitor exit status 0", mon_ok,
           rec.monitor_exit ? std::to_string(*rec.monitor_exit) : "unknown");
  }
  j["checks"] = c.list;

  // Verdict: fail if any check failed; else not judged if a configured check could not be
  // judged or none was judged at all; else pass.
  nlohmann::json reasons = nlohmann::json::array();
  std::size_t passed = 0, failed = 0, not_judged = 0;
  for (const auto& x : c.list) {
    const std::string r = x["result"].get<std::string>();
    if (r == Checker::kPass) ++passed;
    if (r == Checker::kFail) {
      ++failed;
      reasons.push_back(x["kind"] == "condition"
                            ? fmt::format("{}: {}", x["name"].get<std::string>(),
                                          x["measured"].get<std::string>())
                            : fmt::format("{}: {} {} (limit {} {})", x["name"].get<std::string>(),
                                          f_num(x["measured"]), x["unit"].get<std::string>(),
                                          x["kind"] == "max" ? "≤" : "≥", f_num(x["limit"])));
    }
  }
  for (const auto& x : c.list) {
    if (x["result"] == Checker::kNotJudged) {
      ++not_judged;
      if (failed == 0)
        reasons.push_back(fmt::format("{}: not judged ({})", x["name"].get<std::string>(),
                                      x["reason"].get<std::string>()));
    }
  }
  if (failed == 0 && passed == 0 && not_judged == 0) {
    reasons.push_back(
        "no check is configured ([thresholds] is empty and require_clean_exit is "
        "false): nothing was judged");
  }
  j["verdict"] = failed > 0                        ? kVerdictFail
                 : (not_judged > 0 || passed == 0) ? kVerdictNotJudged
                                                   : kVerdictPass;
  j["verdict_reasons"] = reasons;
  j["checks_summary"] = {{"passed", passed},
                         {"failed", failed},
                         {"not_judged", not_judged},
                         {"not_checked", c.list.size() - passed - failed - not_judged}};
  return j;
}

bool soak_passed(const nlohmann::json& analysis) {
  return analysis.value("verdict", "") == kVerdictPass;
}

int soak_exit_code(const nlohmann::json& analysis) {
  const std::string v = analysis.value("verdict", "");
  if (v == kVerdictPass) return hil::rt::kExitOk;
  if (v == kVerdictNotJudged) return hil::rt::kExitNotJudged;
  return hil::rt::kExitFailed;
}

std::string verdict_label(const nlohmann::json& analysis) {
  const std::string v = analysis.value("verdict", "");
  if (v == kVerdictPass) return "PASS";
  if (v == kVerdictNotJudged) return "NOT JUDGED";
  return "FAIL";
}

namespace {

std::string f(const nlohmann::json& v, int decimals = 1) {
  if (v.is_null()) return "–";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  const double d = v.get<double>();
  if (std::abs(d - std::round(d)) < 1e-9 && std::abs(d) < 1e15) return fmt::format("{:.0f}", d);
  return fmt::format("{:.{}f}", d, decimals);
}

std::string mib(double bytes) {
  return fmt::format("{:.1f} MiB", bytes / (1024.0 * 1024.0));
}

}  // namespace

std::string report_markdown(const nlohmann::json& j, const std::string& plot_file) {
  const auto& r = j["run"];
  std::string s;
  s += fmt::format("# {}\n\n", r["title"].get<std::string>());
  s += fmt::format("**Verdict: {}**{}\n\n", verdict_label(j),
                   r["complete"].get<bool>() ? "" : " (partial record: the run had not finished)");
  if (j["verdict"] != kVerdictPass) {
    s += j["verdict"] == kVerdictNotJudged
             ? "Not judged: no check failed, but these could not be judged (a check that saw "
               "nothing does not pass):\n\n"
             : "Failed:\n\n";
    for (const auto& reason : j["verdict_reasons"]) s += "- " + reason.get<std::string>() + "\n";
    s += "\n";
  }
  if (r.contains("early_exit")) {
    const auto& e = r["early_exit"];
    s += fmt::format("**{}** (after {} s of {} s planned); the other processes were stopped.\n\n",
                     e["reason"].get<std::string>(), f(e["after_s"]), f(e["planned_s"]));
    if (!e["output_tail"].empty()) {
      s += fmt::format("Last lines of its output (`{}`):\n\n```\n",
                       e["output_file"].get<std::string>());
      for (const auto& l : e["output_tail"]) s += l.get<std::string>() + "\n";
      s += "```\n\n";
    }
  }
  if (!r["note"].get<std::string>().empty())
    s += fmt::format("> {}\n\n", r["note"].get<std::string>());
  s += fmt::format(
      "- Data: `{}`; configuration: `{}`\n", r["data_dir"].get<std::string>(),
      r["config"].get<std::string>().empty() ? "(defaults)" : r["config"].get<std::string>());
  s += fmt::format(
      "- Duration: {:.0f} s ({:.2f} h), {} monitor seconds; warm-up left out of the "
      "fits: {:.0f} s; interval: {:.0f} s\n",
      r["duration_s"].get<double>(), r["duration_s"].get<double>() / 3600.0,
      f(r["monitor_seconds"]), r["warmup_s"].get<double>(), r["interval_s"].get<double>());
  s += fmt::format("- Exit status: rig {}, monitor {}\n", f(r["rig_exit"]), f(r["monitor_exit"]));
  if (!r["cut_at_s"].is_null()) {
    s += fmt::format(
        "- Record cut at {:.0f} s (`--until`): resources, monitor lines and logs after it "
        "are left out, and so is the monitor's final report; the rig's final report "
        "(whole run) is used as is.\n",
        r["cut_at_s"].get<double>());
  }
  if (r.contains("load1_mean")) {
    s +=
        fmt::format("- Machine load (1-min load average) during the run: mean {:.1f}, max {:.1f}\n",
                    r["load1_mean"].get<double>(), r["load1_max"].get<double>());
  }
  if (!plot_file.empty()) s += fmt::format("\n![trends]({})\n", plot_file);

  s += "\n## Checks\n\n| check | measured | limit | result |\n|---|---|---|---|\n";
  for (const auto& c : j["checks"]) {
    const std::string unit = c["unit"].get<std::string>();
    const std::string op = c["kind"] == "max" ? "≤ " : c["kind"] == "min" ? "≥ " : "";
    const std::string result = c["result"].get<std::string>();
    s += fmt::format(
        "| {} | {}{} | {} | {} |\n", c["name"].get<std::string>(), f(c["measured"], 3),
        unit.empty() || c["measured"].is_null() ? "" : " " + unit,
        c["limit"].is_null()
            ? "–"
            : op + f(c["limit"], 3) + (unit.empty() || c["kind"] == "condition" ? "" : " " + unit),
        result == "not judged" ? "**NOT JUDGED**: " + c["reason"].get<std::string>()
        : result == "fail"     ? "**FAIL**"
                               : result);
  }

  s += "\n## Memory and file descriptors\n\nSlope: least squares over the samples after the "
       "warm-up (start-up allocations are not a leak). Sustained: the lower of the slopes of the "
       "two halves of that window (a leak grows in both; a single bounded step in one); the RSS "
       "slope check uses it, the growth check sees any step.\n\n"
       "| process | samples | RSS at start | RSS first → last (after warm-up) | min / max | slope "
       "| R² | fds first → last (max) |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : j["processes"]) {
    if (!p.value("fitted", false)) {
      s += fmt::format("| {} | {} | – | – | – | – | – | – |\n", p["name"].get<std::string>(),
                       f(p["samples_total"]));
      continue;
    }
    s += fmt::format(
        "| {} | {} | {} KiB | {} → {} KiB | {} / {} KiB | {:+.1f} KiB/h (sustained {:+.1f}) | "
        "{:.2f} | {} → {} ({}) |\n",
        p["name"].get<std::string>(), f(p["samples_fitted"]), f(p["rss_at_start_kib"]),
        f(p["rss_first_kib"]), f(p["rss_last_kib"]), f(p["rss_min_kib"]), f(p["rss_max_kib"]),
        p["rss_slope_kib_per_h"].get<double>(), p["rss_sustained_slope_kib_per_h"].get<double>(),
        p["rss_r_squared"].get<double>(), f(p["fds_first"]), f(p["fds_last"]), f(p["fds_max"]));
  }

  if (j.contains("heap") && !j["heap"].empty()) {
    s += "\nHeap at exit (glibc figures reported by the process; RSS stays flat while the heap "
         "stays within its pre-touched reserve):\n\n| process | reserve | heap | in use at exit |\n"
         "|---|---|---|---|\n";
    for (const auto& item : j["heap"].items()) {
      // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
      const std::string& name = item.key();
      const nlohmann::json& h = item.value();
      const auto kib = [&](const char* k) {
        return h[k].is_number() ? f(nlohmann::json(std::floor(h[k].get<double>() / 1024))) + " KiB"
                                : std::string("–");
      };
      s += fmt::format("| {} | {} | {} | {} |\n", name, kib("reserve_bytes"), kib("heap_bytes"),
                       kib("in_use_bytes"));
    }
  }

  const auto& t = j["timing"];
  s += fmt::format(
      "\n## Loop timing\n\nSource: {}. Cycles {}{}, overruns {} ({} %), skipped "
      "periods {}.\n\n",
      t["source"].get<std::string>(), f(t["cycles"]),
      t["cycles_estimated"].get<bool>() ? " (estimated from the run time)" : "", f(t["overruns"]),
      t["overrun_fraction"].is_null()
          ? std::string("–")
          : fmt::format("{:.3f}", 100.0 * t["overrun_fraction"].get<double>()),
      f(t["skipped_periods"]));
  s += fmt::format(
      "Wake-up latency: p50 {} us, p99 {} us, p99.9 {} us, max {} us. Per-second "
      "maxima: median {} us, p99 {} us. Execution time p99 {} us, max {} us.\n\n",
      f(t["wakeup_p50_us"]), f(t["wakeup_p99_us"]), f(t["wakeup_p999_us"]), f(t["wakeup_max_us"]),
      f(t["wakeup_1s_max_p50_us"]), f(t["wakeup_1s_max_p99_us"]), f(t["exec_p99_us"]),
      f(t["exec_max_us"]));
  s += "Per interval (from the monitor's per-second lines: the wake-up column is the p99 and the "
       "max of the per-second maxima, so it bounds the interval's p99 from above):\n\n"
       "| interval (s) | rate (Hz) | wake-up p99 of 1-s max (us) | wake-up max (us) | overruns | "
       "overruns/s | telemetry missing | bad frames | DUT lat. p99 (us) | DUT lat. max (us) | DUT "
       "dead (s) |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& i : j["intervals"]) {
    s += fmt::format(
        "| {}–{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", f(i["start_s"]),
        f(i["end_s"]), f(i["rate_hz_mean"]), f(i["wakeup_max_us_p99"]), f(i["wakeup_max_us_max"]),
        f(i["overruns"]), f(i["overruns_per_s"]), f(i["telemetry_missing"]), f(i["frames_bad"]),
        f(i["dut_latency_us_p99"]), f(i["dut_latency_us_max"]), f(i["dut_dead_seconds"]));
  }

  const auto& l = j["link"];
  const auto& d = j["dut"];
  const auto& m = j["telemetry"];
  s += fmt::format(
      "\n## Link, DUT and telemetry\n\n- Frames: sent {}, received {}, bad {} (CRC {}), "
      "tx dropped {}, hang-ups {}, reconnects {}\n",
      f(l["frames_sent"]), f(l["frames_received"]), f(l["frames_bad"]), f(l["crc_errors"]),
      f(l["tx_dropped"]), f(l["hangups"]), f(l["reconnects"]));
  s += fmt::format(
      "- DUT latency ({}): p50 {} us, p99 {} us, max {} us; DUT alive in {:.1f} % of the "
      "seconds; {} dut_silent events; max |angle| over the second half {} deg\n",
      d["latency_source"].get<std::string>(), f(d["latency_p50_us"]), f(d["latency_p99_us"]),
      f(d["latency_max_us"]),
      d["alive_fraction"].is_null() ? 0.0 : 100.0 * d["alive_fraction"].get<double>(),
      f(d["silent_events"]), f(d["max_abs_angle_window_deg"], 2));
  s += fmt::format(
      "- Telemetry: {} gap events, {} samples missing at the monitor, {} queue drops and "
      "{} publish errors in the rig, DDS sample_lost {}\n",
      f(m["gap_events"]), f(m["missing_samples"]), f(m["queue_drops"]), f(m["publish_errors"]),
      f(m["dds_samples_lost"]));

  const auto& g = j["logs"];
  s += "\n## Log volume\n\n| file | lines | bytes |\n|---|---|---|\n";
  for (const auto& x : g["files"]) {
    s += fmt::format("| {} | {} | {} |\n", x["file"].get<std::string>(), f(x["lines"]),
                     f(x["bytes"]));
  }
  s += fmt::format(
      "\nRate: {} bytes/h ({} lines/h). Over 24 h: {} of text; in the journal, with "
      "≈{} bytes of per-entry overhead, about {}.\n",
      f(g["bytes_per_h"], 0), f(g["lines_per_h"], 0),
      g["text_bytes_24h"].is_null() ? "–" : mib(g["text_bytes_24h"].get<double>()),
      f(g["journal_overhead_bytes_per_line"]),
      g["journal_bytes_24h_estimate"].is_null()
          ? "–"
          : mib(g["journal_bytes_24h_estimate"].get<double>()));
  return s;
}

}  // namespace hil::soak
